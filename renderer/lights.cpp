#include "renderer/lights.h"

#include <fmt/format.h>

#include "renderer/proto_conversions.h"
#include "renderer/scene_geometry.h"
#include "renderer/util/sampling.h"

namespace tessera {

std::optional<LightSample> PointLight::sample(const Vec3& p, const Vec3&, float, Vec2) const {
  Vec3 d = position_ - p;
  float dist2 = d.length2();
  if (!(dist2 > 0)) return std::nullopt;
  float dist = std::sqrt(dist2);
  return LightSample{position_, d / dist, dist, intensity_ / dist2};
}

SpotLight::SpotLight(Vec3 position, Vec3 direction, Color intensity, float coneDegrees,
                     float falloffDegrees)
    : position_(position), axis_(normalizedSafe(direction)), intensity_(intensity) {
  float inner = std::min(coneDegrees, 180.0f) * kPi / 180.0f;
  float outer = std::min(coneDegrees + falloffDegrees, 180.0f) * kPi / 180.0f;
  cosInner_ = std::cos(inner);
  cosOuter_ = std::cos(outer);
}

std::optional<LightSample> SpotLight::sample(const Vec3& p, const Vec3&, float, Vec2) const {
  Vec3 d = position_ - p;
  float dist2 = d.length2();
  if (!(dist2 > 0)) return std::nullopt;
  float dist = std::sqrt(dist2);
  Vec3 wi = d / dist;
  float cosA = (-wi).dot(axis_);
  float falloff;
  if (cosA >= cosInner_) {
    falloff = 1;
  } else if (cosA <= cosOuter_) {
    return std::nullopt;
  } else {
    float t = (cosA - cosOuter_) / (cosInner_ - cosOuter_);
    falloff = t * t * (3 - 2 * t);  // smoothstep edge
  }
  return LightSample{position_, wi, dist, intensity_ * (falloff / dist2)};
}

float SpotLight::power() const {
  // Solid angle of the cone up to the middle of the edge.
  float cosMid = 0.5f * (cosInner_ + cosOuter_);
  return luminance(intensity_) * 2 * kPi * (1 - cosMid);
}

Vec3 PlanarShape::pointAt(Vec2 u) const {
  switch (kind) {
    case Kind::kRectangle:
      return a + b * u.x + c * u.y;
    case Kind::kDisk: {
      // Polar map, area-preserving; zones are annular sectors of equal area.
      float r = radius * std::sqrt(u.x);
      float phi = 2 * kPi * u.y;
      return a + diskU * (r * std::cos(phi)) + diskV * (r * std::sin(phi));
    }
    case Kind::kTriangle: {
      Vec2 bc = sampleTriangleBarycentrics(u);
      return a * (1 - bc.x - bc.y) + b * bc.x + c * bc.y;
    }
  }
  return a;
}

Vec2 PlanarShape::unitSquareOf(const Vec3& q) const {
  auto unit = [](float x) { return std::clamp(x, 0.0f, 1.0f); };
  // (s, t) with q = origin + e1 s + e2 t, by the normal equations of the two edges.
  auto edgeCoordinates = [&](const Vec3& origin, const Vec3& e1, const Vec3& e2) {
    Vec3 d = q - origin;
    float a11 = e1.dot(e1), a12 = e1.dot(e2), a22 = e2.dot(e2);
    float b1 = e1.dot(d), b2 = e2.dot(d);
    float det = a11 * a22 - a12 * a12;
    if (!(det > 0)) return Vec2(0, 0);
    return Vec2((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det);
  };
  switch (kind) {
    case Kind::kRectangle: {
      Vec2 st = edgeCoordinates(a, b, c);
      return Vec2(unit(st.x), unit(st.y));
    }
    case Kind::kDisk: {
      Vec3 d = q - a;
      float x = d.dot(diskU), y = d.dot(diskV);
      float phi = std::atan2(y, x);
      if (phi < 0) phi += 2 * kPi;
      float r2 = radius > 0 ? (x * x + y * y) / (radius * radius) : 0.0f;
      return Vec2(unit(r2), unit(phi / (2 * kPi)));
    }
    case Kind::kTriangle: {
      // Barycentrics (b1, b2) of the vertices b and c; sampleTriangleBarycentrics gives
      // b1 = u.y sqrt(u.x), b2 = 1 - sqrt(u.x).
      Vec2 bc = edgeCoordinates(a, b - a, c - a);
      float su = unit(1.0f - bc.y);
      return Vec2(su * su, su > 0 ? unit(bc.x / su) : 0.0f);
    }
  }
  return Vec2(0, 0);
}

namespace {
int zoneGrid(int zones) {
  return std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<float>(zones)))));
}

std::vector<Vec3> zoneCentres(const PlanarShape& shape, int grid) {
  std::vector<Vec3> centres;
  centres.reserve(grid * grid);
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i)
      centres.push_back(shape.pointAt(Vec2((i + 0.5f) / grid, (j + 0.5f) / grid)));
  return centres;
}
}  // namespace

AreaLight::AreaLight(PlanarShape shape, Color radiance, bool twoSided, int zones, bool foundByRays)
    : shape_(shape),
      radiance_(radiance),
      twoSided_(twoSided),
      foundByRays_(foundByRays),
      grid_(zoneGrid(zones)),
      zones_(zoneCentres(shape_, grid_), shape_.normal, twoSided) {}

float AreaLight::power() const {
  return luminance(radiance_) * kPi * shape_.area * (twoSided_ ? 2.0f : 1.0f);
}

float AreaLight::emittingCosine(const Vec3& wi) const {
  float cosL = -wi.dot(shape_.normal);
  return twoSided_ ? std::fabs(cosL) : cosL;
}

std::optional<LightSample> AreaLight::sample(const Vec3& p, const Vec3& n, float uZone,
                                             Vec2 u) const {
  const int zones = grid_ * grid_;
  float weights[LightZones::kMaxZones];
  const float total = zones_.weigh(p, n, weights);
  if (!(total > 0)) return std::nullopt;
  // Invert the discrete CDF with the stratified zone sample.
  float target = uZone * total;
  int zone = 0;
  float acc = 0;
  for (; zone < zones - 1; ++zone) {
    if (acc + weights[zone] > target) break;
    acc += weights[zone];
  }
  float zoneProb = weights[zone] / total;
  int zi = zone % grid_, zj = zone / grid_;
  Vec2 uv((zi + u.x) / grid_, (zj + u.y) / grid_);
  Vec3 q = shape_.pointAt(uv);
  Vec3 d = q - p;
  float dist2 = d.length2();
  if (!(dist2 > 0)) return std::nullopt;
  float dist = std::sqrt(dist2);
  Vec3 wi = d / dist;
  float cosL = emittingCosine(wi);
  if (cosL <= 0) return std::nullopt;
  // pdf in area = zoneProb * zones / area.
  float pdfArea = zoneProb * zones / shape_.area;
  Color c = radiance_ * (cosL / (dist2 * pdfArea));
  return LightSample{q, wi, dist, c, pdfArea * dist2 / cosL};
}

float AreaLight::pdf(const Vec3& p, const Vec3& n, const Vec3& q) const {
  Vec3 d = q - p;
  float dist2 = d.length2();
  if (!(dist2 > 0)) return 0;
  float cosL = emittingCosine(d / std::sqrt(dist2));
  if (cosL <= 0) return 0;
  float weights[LightZones::kMaxZones];
  const float total = zones_.weigh(p, n, weights);
  if (!(total > 0)) return 0;
  // The zone sample() would have drawn q from: the cell of the zone grid q maps back to.
  Vec2 uv = shape_.unitSquareOf(q);
  int zi = std::min(grid_ - 1, static_cast<int>(uv.x * grid_));
  int zj = std::min(grid_ - 1, static_cast<int>(uv.y * grid_));
  float zoneProb = weights[zj * grid_ + zi] / total;
  float pdfArea = zoneProb * (grid_ * grid_) / shape_.area;
  return pdfArea * dist2 / cosL;
}

std::optional<SphereLight::Cone> SphereLight::coneSeenFrom(float dist2) const {
  const float r2 = radius_ * radius_;
  // Inside the light its surface faces away, and a point on it (a hit on an emissive sphere,
  // whose rounded distance may fall either side of the radius) cannot see the convex surface.
  if (dist2 <= r2 * (1 + 1e-3f)) return std::nullopt;
  const float sin2Max = r2 / dist2;
  Cone cone;
  cone.cosMax = std::sqrt(std::max(0.0f, 1 - sin2Max));
  // 1 - cos computed as sin^2 / (1 + cos): exact for tiny, distant spheres.
  const float oneMinusCos = sin2Max / (1 + cone.cosMax);
  if (!(oneMinusCos > 0)) return std::nullopt;
  cone.pdf = 1.0f / (2 * kPi * oneMinusCos);
  return cone;
}

std::optional<LightSample> SphereLight::sample(const Vec3& p, const Vec3&, float, Vec2 u) const {
  Vec3 d = centre_ - p;
  float dist2 = d.length2();
  const auto cone = coneSeenFrom(dist2);
  if (!cone) return std::nullopt;
  float dist = std::sqrt(dist2);
  Frame frame = Frame::fromNormal(d / dist);
  Vec3 wi = frame.toWorld(sampleUniformCone(u, cone->cosMax));
  // Distance to the near intersection with the sphere.
  float b = wi.dot(d);
  float disc = std::max(0.0f, b * b - (dist2 - radius_ * radius_));
  float t = b - std::sqrt(disc);
  return LightSample{p + wi * t, wi, t, radiance_ / cone->pdf, cone->pdf};
}

float SphereLight::pdf(const Vec3& p, const Vec3&, const Vec3&) const {
  // Uniform in the cone the sphere subtends: every point a ray from p reaches first is in it.
  const auto cone = coneSeenFrom((centre_ - p).length2());
  return cone ? cone->pdf : 0.0f;
}

namespace {
// cos at the receiver, or 1 without a normal (a point in a medium).
float receiverCosine(const Vec3& n, const Vec3& w) {
  return n.length2() > 0 ? std::max(0.0f, w.dot(n)) : 1.0f;
}
}  // namespace

float PointLight::estimate(const Vec3& p, const Vec3& n) const {
  Vec3 d = position_ - p;
  float dist2 = std::max(d.length2(), 1e-30f);
  return luminance(intensity_) * receiverCosine(n, d / std::sqrt(dist2)) / dist2;
}

float SpotLight::estimate(const Vec3& p, const Vec3& n) const {
  auto s = sample(p, n, 0.0f, Vec2(0, 0));
  return s ? luminance(s->contribution) * receiverCosine(n, s->wi) : 0.0f;
}

float AreaLight::estimate(const Vec3& p, const Vec3& n) const {
  // Irradiance from the shape as if it were concentrated at its centre, capped by that of a
  // whole hemisphere of this radiance (pi L) so that nearby points do not blow it up.
  Vec3 d = shape_.pointAt(Vec2(0.5f, 0.5f)) - p;
  float dist2 = std::max(d.length2(), 1e-30f);
  Vec3 w = d / std::sqrt(dist2);
  float cosL = -w.dot(shape_.normal);
  if (twoSided_) cosL = std::fabs(cosL);
  float e =
      luminance(radiance_) * shape_.area * std::max(0.0f, cosL) * receiverCosine(n, w) / dist2;
  return std::min(e, kPi * luminance(radiance_));
}

float SphereLight::estimate(const Vec3& p, const Vec3& n) const {
  Vec3 d = centre_ - p;
  float dist2 = std::max(d.length2(), radius_ * radius_);
  float e = luminance(radiance_) * kPi * radius_ * radius_ / dist2;
  // The sphere may be partly below the horizon: the cosine to its centre, not below zero
  // unless it is wholly below.
  float c = receiverCosine(n, d / std::sqrt(d.length2() > 0 ? d.length2() : 1.0f));
  float sinMax = std::sqrt(std::min(1.0f, radius_ * radius_ / dist2));
  return std::min(e * std::max(c, sinMax * 0.5f), kPi * luminance(radiance_));
}

std::optional<PlanarShape> parallelogramOf(const PlanarShape& first, const PlanarShape& second) {
  if (first.kind != PlanarShape::Kind::kTriangle || second.kind != PlanarShape::Kind::kTriangle)
    return std::nullopt;
  if (first.normal.dot(second.normal) < 0.99999f) return std::nullopt;
  const Vec3 p[3] = {first.a, first.b, first.c};
  const Vec3 q[3] = {second.a, second.b, second.c};
  float longest = 0;
  for (int k = 0; k < 3; ++k) longest = std::max(longest, (p[k] - p[(k + 1) % 3]).length());
  const float tolerance = 1e-5f * longest;
  auto same = [&](const Vec3& x, const Vec3& y) { return (x - y).length() <= tolerance; };
  // The vertex of each triangle that the other does not share.
  int ownFirst = -1, ownSecond = -1, shared = 0;
  for (int i = 0; i < 3; ++i) {
    bool found = false;
    for (int j = 0; j < 3; ++j) found |= same(p[i], q[j]);
    if (found)
      ++shared;
    else
      ownFirst = i;
  }
  for (int j = 0; j < 3; ++j) {
    bool found = false;
    for (int i = 0; i < 3; ++i) found |= same(q[j], p[i]);
    if (!found) ownSecond = j;
  }
  if (shared != 2 || ownFirst < 0 || ownSecond < 0) return std::nullopt;
  const Vec3& corner = p[ownFirst];
  const Vec3& s0 = p[(ownFirst + 1) % 3];
  const Vec3& s1 = p[(ownFirst + 2) % 3];
  if (!same(q[ownSecond], s0 + s1 - corner)) return std::nullopt;
  PlanarShape quad;
  quad.kind = PlanarShape::Kind::kRectangle;
  quad.a = corner;
  quad.b = s0 - corner;
  quad.c = s1 - corner;
  const Vec3 cr = quad.b.cross(quad.c);
  quad.area = cr.length();
  if (!(quad.area > 0)) return std::nullopt;
  quad.normal = first.normal;
  return quad;
}

bool emissiveStaticSphere(const SceneObject& rec, const MaterialTable& materials) {
  return rec.kind == SceneObject::Kind::kSphere && !rec.moving && rec.radius > 0 &&
         materials.materials[rec.material].isEmissive();
}

std::vector<MeshEmitter> meshEmitters(const SceneObject& rec, const MaterialTable& materials) {
  std::vector<MeshEmitter> out;
  if (rec.kind != SceneObject::Kind::kMesh) return out;
  auto triangleShape = [&](size_t t) {
    PlanarShape s;
    s.kind = PlanarShape::Kind::kTriangle;
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      v[k] = rec.mesh.positions[rec.mesh.indices[3 * t + k]];
      if (rec.moving) v[k] = transformPoint(rec.steps[0], v[k]);
    }
    s.a = v[0];
    s.b = v[1];
    s.c = v[2];
    Vec3 cr = (v[1] - v[0]).cross(v[2] - v[0]);
    s.area = 0.5f * cr.length();
    s.normal = normalizedSafe(cr);
    if (!rec.mesh.normals.empty()) {
      Vec3 avg = rec.mesh.normals[rec.mesh.indices[3 * t]] +
                 rec.mesh.normals[rec.mesh.indices[3 * t + 1]] +
                 rec.mesh.normals[rec.mesh.indices[3 * t + 2]];
      if (rec.moving) avg = transformNormal(rec.worldToObject, avg);  // steps[0]
      if (avg.dot(s.normal) < 0) s.normal = -s.normal;  // the author's normals say the front
    }
    return s;
  };
  const auto& triangleMaterial = rec.mesh.triangleMaterial;
  for (size_t t = 0; t < triangleMaterial.size(); ++t) {
    const int material = triangleMaterial[t];
    if (!materials.materials[material].isEmissive()) continue;
    const PlanarShape s = triangleShape(t);
    // A quad split into two triangles (the usual OBJ light) is sampled as one parallelogram:
    // one shadow ray and one zone grid instead of two.
    if (t + 1 < triangleMaterial.size() && triangleMaterial[t + 1] == material) {
      if (auto quad = parallelogramOf(s, triangleShape(t + 1))) {
        out.push_back({*quad, material, 2, static_cast<int>(t)});
        ++t;
        continue;
      }
    }
    out.push_back({s, material, 1, static_cast<int>(t)});
  }
  return out;
}

int SceneLights::lightAt(int object, int primitive) const {
  if (object < 0 || static_cast<size_t>(object) >= lightOfPrimitive.size()) return -1;
  const std::vector<int>& of = lightOfPrimitive[object];
  if (primitive < 0 || static_cast<size_t>(primitive) >= of.size()) return -1;
  return of[primitive];
}

SceneLights makeLights(const v1::Scene& scene, uint32_t defaultZones, MaterialTable& materials,
                       std::vector<SceneObject>& objects) {
  SceneLights out;
  // Light objects are appended to `objects` below; their primitives map to their lights.
  std::vector<std::pair<size_t, std::vector<int>>> lightObjects;
  for (int i = 0; i < scene.lights_size(); ++i) {
    const auto& l = scene.lights(i);
    int zones = l.zones() ? static_cast<int>(l.zones()) : static_cast<int>(defaultZones);
    // Area lights are also visible geometry with an emissive material.
    auto emitterMaterial = [&](const v1::Rgb& radiance, bool twoSided) {
      Material m;
      m.name = fmt::format("lights[{}]", i);
      m.emission = toColor(radiance);
      m.twoSided = twoSided;
      materials.materials.push_back(m);
      materials.names.push_back("");
      return static_cast<int>(materials.materials.size() - 1);
    };
    SceneObject rec;
    rec.name = l.name().empty() ? fmt::format("light{}", i) : l.name();
    rec.steps.push_back(Imath::M44f());
    switch (l.shape_case()) {
      case v1::Light::kPoint:
        out.lights.push_back(std::make_unique<PointLight>(toVec3(l.point().position()),
                                                          toColor(l.point().intensity())));
        out.pointLights++;
        continue;
      case v1::Light::kSpot:
        out.lights.push_back(std::make_unique<SpotLight>(
            toVec3(l.spot().position()), toVec3(l.spot().direction()),
            toColor(l.spot().intensity()), static_cast<float>(l.spot().cone_degrees()),
            static_cast<float>(l.spot().falloff_degrees())));
        out.pointLights++;
        continue;
      case v1::Light::kRect: {
        PlanarShape s;
        s.kind = PlanarShape::Kind::kRectangle;
        s.a = toVec3(l.rect().corner());
        s.b = toVec3(l.rect().edge1());
        s.c = toVec3(l.rect().edge2());
        Vec3 cr = s.b.cross(s.c);
        s.area = cr.length();
        s.normal = normalizedSafe(cr);
        out.lights.push_back(std::make_unique<AreaLight>(s, toColor(l.rect().radiance()),
                                                         l.rect().two_sided(), zones));
        int mat = emitterMaterial(l.rect().radiance(), l.rect().two_sided());
        rec.mesh.positions = {s.a, s.a + s.b, s.a + s.b + s.c, s.a + s.c};
        rec.mesh.indices = {0, 1, 2, 0, 2, 3};
        rec.mesh.triangleMaterial = {mat, mat};
        break;
      }
      case v1::Light::kDisk: {
        PlanarShape s;
        s.kind = PlanarShape::Kind::kDisk;
        s.a = toVec3(l.disk().center());
        s.normal = normalizedSafe(toVec3(l.disk().normal()));
        s.radius = static_cast<float>(l.disk().radius());
        Frame f = Frame::fromNormal(s.normal);
        s.diskU = f.t;
        s.diskV = f.b;
        s.area = kPi * s.radius * s.radius;
        out.lights.push_back(std::make_unique<AreaLight>(s, toColor(l.disk().radiance()),
                                                         l.disk().two_sided(), zones));
        rec.kind = SceneObject::Kind::kDisk;
        rec.centre = s.a;
        rec.normal = s.normal;
        rec.radius = s.radius;
        rec.material = emitterMaterial(l.disk().radiance(), l.disk().two_sided());
        break;
      }
      case v1::Light::kSphere: {
        out.lights.push_back(std::make_unique<SphereLight>(toVec3(l.sphere().center()),
                                                           static_cast<float>(l.sphere().radius()),
                                                           toColor(l.sphere().radiance())));
        rec.kind = SceneObject::Kind::kSphere;
        rec.centre = toVec3(l.sphere().center());
        rec.radius = static_cast<float>(l.sphere().radius());
        rec.material = emitterMaterial(l.sphere().radiance(), false);
        break;
      }
      default:
        continue;
    }
    out.areaLights++;
    rec.emittersSampled = true;
    const int light = static_cast<int>(out.lights.size() - 1);
    lightObjects.push_back({objects.size(), std::vector<int>(rec.mesh.indices.size() / 3, light)});
    if (rec.kind != SceneObject::Kind::kMesh) lightObjects.back().second = {light};
    objects.push_back(std::move(rec));
  }
  out.lightOfPrimitive.resize(objects.size());
  for (auto& [object, lights] : lightObjects) out.lightOfPrimitive[object] = std::move(lights);
  // Emissive triangles of meshes become triangle area lights (moving ones at shutter open).
  // (Only the scene's objects: the geometry of the lights above comes after them.)
  for (int oi = 0; oi < scene.objects_size(); ++oi) {
    auto& rec = objects[oi];
    if (rec.kind != SceneObject::Kind::kMesh) continue;
    size_t emissive = 0;
    for (int m : rec.mesh.triangleMaterial)
      if (materials.materials[m].isEmissive()) ++emissive;
    if (!emissive) continue;
    rec.emittersSampled = true;
    int zonesPerTriangle =
        std::max<int>(1, static_cast<int>(defaultZones / std::max<size_t>(1, emissive)));
    // A moving mesh's triangles are sampled where they are at shutter open, and rays find them
    // elsewhere: their light comes from light samples alone.
    std::vector<int>& lightOf = out.lightOfPrimitive[oi];
    lightOf.assign(rec.mesh.indices.size() / 3, -1);
    for (const MeshEmitter& e : meshEmitters(rec, materials)) {
      const Material& m = materials.materials[e.material];
      out.lights.push_back(std::make_unique<AreaLight>(
          e.shape, m.emission, m.twoSided, e.triangles * zonesPerTriangle, !rec.moving));
      out.areaLights++;
      if (rec.moving) continue;
      for (int k = 0; k < e.triangles; ++k)
        lightOf[e.firstTriangle + k] = static_cast<int>(out.lights.size() - 1);
    }
  }
  // An emissive static sphere among the scene's objects is a sphere light: without one, only a
  // path tracer's BSDF rays that happen to hit it would carry its light.
  for (int oi = 0; oi < scene.objects_size(); ++oi) {
    auto& rec = objects[oi];
    if (!emissiveStaticSphere(rec, materials)) continue;
    rec.emittersSampled = true;
    out.lights.push_back(std::make_unique<SphereLight>(rec.centre, rec.radius,
                                                       materials.materials[rec.material].emission));
    out.areaLights++;
    out.lightOfPrimitive[oi] = {static_cast<int>(out.lights.size() - 1)};
  }
  float acc = 0;
  for (const auto& l : out.lights) {
    acc += std::max(0.0f, l->power());
    out.powerCdf.push_back(acc);
  }
  return out;
}

}  // namespace tessera
