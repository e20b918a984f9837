#include "renderer/prepared_frame.h"

#include <fmt/format.h>

#include "renderer/embree_scene.h"
#include "renderer/proto_conversions.h"
#include "renderer/radiosity_view.h"
#include "renderer/scene_error.h"
#include "renderer/scene_files.h"
#include "renderer/textures/lat_long_environment.h"
#include "renderer/textures/texture_error.h"

namespace tessera {
namespace {

void buildEnvironment(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                      FrameBuild& b) {
  const auto& env = scene.environment();
  b.reflectionMapping = env.reflection_mapping();
  if (env.map().empty()) return;
  textures::LatLongEnvironmentOptions options;
  if (env.has_intensity_scale()) {
    if (!(std::isfinite(env.intensity_scale()) && env.intensity_scale() >= 0))
      throw SceneError(
          fmt::format("environment.intensity_scale must be a finite number >= 0 (got {})",
                      env.intensity_scale()));
    options.intensityScale = static_cast<float>(env.intensity_scale());
  }
  if (!std::isfinite(env.rotation_degrees()))
    throw SceneError("environment.rotation_degrees must be a finite number");
  options.rotationDegrees = static_cast<float>(env.rotation_degrees());
  std::filesystem::path file = resolveSceneFile(assetRoot, env.map(), "environment.map");
  b.files.push_back(file);
  try {
    b.environmentMap = std::make_unique<textures::LatLongEnvironment>(
        textures::LatLongEnvironment::load(file, "environment.map", options));
  } catch (const TextureError& e) {
    throw SceneError(e.what());
  }
  b.environmentSampled = !env.has_as_light() || env.as_light();
}

void buildSurfaceDetail(const std::filesystem::path& assetRoot, FrameBuild& b) {
  MaterialTable& t = b.geometry.materials;
  for (size_t i = 0; i < t.materials.size(); ++i) {
    const v1::Material& source = t.sources[i];
    if (!wantsSurfaceDetail(source)) continue;
    const std::string& owner = t.owners[i];
    auto resolve = [&](const std::string& path, const std::string& field) {
      std::filesystem::path file = resolveSceneFile(assetRoot, path, owner + "." + field);
      b.files.push_back(file);
      return file;
    };
    auto images = [&]() -> textures::ImageTextures& {
      if (!b.textures) b.textures = std::make_unique<textures::ImageTextures>();
      return *b.textures;
    };
    b.surfaceDetails.push_back(makeSurfaceDetail(source, owner, resolve, images));
    t.materials[i].surfaceDetail = static_cast<int>(b.surfaceDetails.size() - 1);
  }
}

}  // namespace

FrameBuild::FrameBuild() = default;
FrameBuild::~FrameBuild() = default;

std::shared_ptr<const FrameBuild> buildFrame(const v1::Scene& scene,
                                             const std::filesystem::path& assetRoot, int frame) {
  validateScene(scene, "scene");
  auto b = std::make_shared<FrameBuild>();
  b->scene = scene;
  b->frame = frame;
  b->settings = effectiveSettings(scene);
  const ShutterInterval shutter = frameShutter(scene, frame);
  b->camera = std::make_unique<Camera>(scene.camera(), shutter.open, shutter.close);
  b->background = toColor(scene.environment().color());
  buildEnvironment(scene, assetRoot, *b);
  b->geometry = buildSceneGeometry(scene, assetRoot, shutter.open, shutter.close);
  b->files.insert(b->files.end(), b->geometry.files.begin(), b->geometry.files.end());
  buildSurfaceDetail(assetRoot, *b);
  b->lights = makeLights(scene, b->settings.lightZones, b->geometry.materials, b->geometry.objects);
  for (SceneObject& o : b->geometry.objects)
    if (o.kind == SceneObject::Kind::kMesh) o.mesh.faceNormals = orientedFaceNormals(o.mesh);
  b->embree = std::make_unique<EmbreeScene>(b->geometry.objects);
  return b;
}

Color FrameBuild::radiosityReflectivity(int materialIndex) const {
  const Material& m = geometry.materials.materials.at(materialIndex);
  if (!m.hasSurfaceDetail()) return m.diffuse;
  const SurfaceDetail& d = surfaceDetails[m.surfaceDetail];
  if (d.procedural) return d.proceduralMean * m.diffuseScale;
  if (d.diffuseMap.valid()) return textures->meanColor(d.diffuseMap) * m.diffuse;
  return m.diffuse;
}

PreparedFrame::PreparedFrame(std::shared_ptr<const FrameBuild> build, RenderPlan plan,
                             std::shared_ptr<const RadiositySolutionView> radiosity)
    : build_(std::move(build)), plan_(std::move(plan)), radiosity_(std::move(radiosity)) {}

namespace {
RenderPlan planOf(const FrameBuild& b) {
  return planFrame(b.scene, b.frame, summarizeGeometry(b.scene, b.geometry));
}
}  // namespace

PreparedFrame::PreparedFrame(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                             int frame, std::shared_ptr<const RadiositySolutionView> radiosity)
    : build_(buildFrame(scene, assetRoot, frame)),
      plan_(planOf(*build_)),
      radiosity_(std::move(radiosity)) {}

std::optional<SurfaceHit> PreparedFrame::intersect(const Ray& ray, float tMax) const {
  const std::optional<EmbreeHit> eh =
      build_->embree->intersect(ray.origin, ray.direction, tMax, ray.time);
  if (!eh) return std::nullopt;
  std::optional<SurfaceHit> result(std::in_place);  // built in place: no copy on return
  describeHit(ray, *eh, *result);
  return result;
}

void PreparedFrame::intersectCoherent(std::span<const Ray> rays,
                                      std::span<std::optional<SurfaceHit>> hits) const {
  const EmbreeScene& embree = *build_->embree;
  if (!embree.packetsMatchSingleRays() || rays.size() < 2) {
    for (size_t i = 0; i < rays.size(); ++i) hits[i] = intersect(rays[i]);
    return;
  }
  for (size_t first = 0; first < rays.size(); first += kMaxPacketRays) {
    const size_t count = std::min(kMaxPacketRays, rays.size() - first);
    EmbreeRay packet[kMaxPacketRays];
    for (size_t i = 0; i < count; ++i) {
      const Ray& r = rays[first + i];
      packet[i] = EmbreeRay{r.origin, r.direction, std::numeric_limits<float>::infinity(), r.time};
    }
    std::optional<EmbreeHit> found[kMaxPacketRays];
    embree.intersectCoherent(std::span(packet, count), std::span(found, count));
    for (size_t i = 0; i < count; ++i) {
      std::optional<SurfaceHit>& hit = hits[first + i];
      if (!found[i]) {
        hit.reset();
        continue;
      }
      describeHit(rays[first + i], *found[i], hit.emplace());
    }
  }
}

namespace {

// The hit on `o` in its object space (world space for a static object): p, ng, ns, uv,
// barycentric and material. `fromWorld`: the inverse of a moving object's transform at the ray's
// time (null for a static object).
void describeObjectSpaceHit(const SceneObject& o, const std::vector<Material>& materials,
                            const Ray& ray, const Imath::M44f* fromWorld, const EmbreeHit& eh,
                            SurfaceHit& hit) {
  switch (o.kind) {
    case SceneObject::Kind::kMesh: {
      const auto& mesh = o.mesh;
      const uint32_t* tri = &mesh.indices[3 * eh.primitive];
      const uint32_t i0 = tri[0], i1 = tri[1], i2 = tri[2];
      const float u = eh.u, v = eh.v, w = 1 - u - v;
      hit.barycentric = Vec2(u, v);
      const Vec3 &a = mesh.positions[i0], &b = mesh.positions[i1], &c = mesh.positions[i2];
      hit.p = a * w + b * u + c * v;
      const Vec3& ng = mesh.faceNormals[eh.primitive];  // already on the author's front side
      hit.ng = ng;
      if (!mesh.normals.empty()) {
        const Vec3 ns =
            normalizedSafe(mesh.normals[i0] * w + mesh.normals[i1] * u + mesh.normals[i2] * v, ng);
        hit.ns = ns.dot(ng) < 0 ? ng : ns;
      } else {
        hit.ns = ng;
      }
      if (!mesh.uvs.empty())
        hit.uv = mesh.uvs[i0] * w + mesh.uvs[i1] * u + mesh.uvs[i2] * v;
      else
        hit.uv = Vec2(u, v);
      hit.material = &materials[mesh.triangleMaterial[eh.primitive]];
      return;
    }
    case SceneObject::Kind::kSphere: {
      Vec3 org = ray.origin, dir = ray.direction;
      if (fromWorld) {
        fromWorld->multVecMatrix(ray.origin, org);
        fromWorld->multDirMatrix(ray.direction, dir);
      }
      const Vec3 local = org + dir * eh.t - o.centre;
      const Vec3 n = normalizedSafe(local);
      hit.p = o.centre + n * o.radius;  // projected back onto the surface
      hit.ng = n;
      hit.ns = n;
      const float phi = std::atan2(n.z, n.x);
      hit.uv = Vec2(0.5f + phi / (2 * kPi), std::acos(std::clamp(n.y, -1.0f, 1.0f)) / kPi);
      hit.material = &materials[o.material];
      return;
    }
    case SceneObject::Kind::kDisk: {
      const Vec3 q = ray.origin + ray.direction * eh.t;
      hit.p = q - o.normal * (q - o.centre).dot(o.normal);
      hit.ng = o.normal;
      hit.ns = o.normal;
      hit.material = &materials[o.material];
      return;
    }
  }
}

}  // namespace

void PreparedFrame::describeHit(const Ray& ray, const EmbreeHit& embreeHit, SurfaceHit& hit) const {
  const SceneObject& o = objects()[embreeHit.object];
  hit.t = embreeHit.t;
  hit.object = static_cast<int>(embreeHit.object);
  hit.primitive = static_cast<int>(embreeHit.primitive);
  hit.emitterSampled = o.emittersSampled;
  if (!o.moving) {
    // Object space is world space: nothing to transform (a static hit builds no matrices).
    describeObjectSpaceHit(o, materials(), ray, nullptr, embreeHit, hit);
    hit.objectP = hit.p;
  } else {
    // At the ray's time.
    const Imath::M44f toWorld = objectToWorldAt(o, ray.time);
    const Imath::M44f fromWorld = toWorld.inverse();
    describeObjectSpaceHit(o, materials(), ray, &fromWorld, embreeHit, hit);
    hit.objectP = hit.p;
    hit.p = transformPoint(toWorld, hit.objectP);
    hit.ng = transformNormal(fromWorld, hit.ng);
    hit.ns = transformNormal(fromWorld, hit.ns);
  }
  hit.frontFace = ray.direction.dot(hit.ng) < 0;
  // A sphere light samples its outside only (SphereLight::sample gives nothing from within), so
  // the inside of a two-sided emitting sphere is lit by the rays that hit it.
  if (o.kind == SceneObject::Kind::kSphere && !hit.frontFace) hit.emitterSampled = false;
}

float PreparedFrame::offsetFor(const Vec3& p) const {
  // 64 ulps of the largest coordinate, with a floor tied to the scene's size for points near
  // the origin: both scale with the scene, so 1e-4 and 1e6 scenes behave alike.
  return 64.0f * 1.1920929e-7f * maxAbs(p) + 1e-6f * sceneRadius();
}

Ray PreparedFrame::spawnRay(const SurfaceHit& hit, const Vec3& dir, float time) const {
  float side = dir.dot(hit.ng) >= 0 ? 1.0f : -1.0f;
  Ray r;
  r.origin = hit.p + hit.ng * (side * offsetFor(hit.p));
  r.direction = dir;
  r.time = time;
  return r;
}

bool PreparedFrame::occluded(const Vec3& from, const Vec3& n, const Vec3& dir, float distance,
                             float time) const {
  float side = dir.dot(n) >= 0 ? 1.0f : -1.0f;
  Vec3 org = from + n * (side * offsetFor(from));
  Vec3 to = from + dir * distance;
  float tfar = distance - offsetFor(to) - offsetFor(from);
  if (!(tfar > 0)) return false;
  return build_->embree->occluded(org, dir, tfar, time);
}

bool PreparedFrame::escapes(const Vec3& from, const Vec3& n, const Vec3& dir, float time) const {
  float side = dir.dot(n) >= 0 ? 1.0f : -1.0f;
  Vec3 org = from + n * (side * offsetFor(from));
  return !build_->embree->occluded(org, dir, std::numeric_limits<float>::infinity(), time);
}

}  // namespace tessera
