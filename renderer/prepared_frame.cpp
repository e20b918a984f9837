#include "renderer/prepared_frame.h"

#include <Imath/ImathBox.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <map>
#include <mutex>

#include "renderer/obj_import.h"
#include "renderer/proto_conversions.h"
#include "renderer/radiosity_view.h"
#include "renderer/scene_error.h"
#include "renderer/textures/lat_long_environment.h"
#include "renderer/textures/texture_error.h"
#include "renderer/transforms.h"
#include "renderer/util/confined_path.h"
#include "renderer/util/embree_ray.h"

namespace tessera {
namespace {

// Embree reports errors through a callback; it records them so the caller can throw.
thread_local std::string gEmbreeError;
void embreeErrorCallback(void*, RTCError code, const char* message) {
  if (code == RTC_ERROR_NONE) return;
  gEmbreeError = fmt::format("Embree error {}: {}", static_cast<int>(code),
                             message ? message : "(no message)");
}
void throwOnEmbreeError(RTCDevice device, const char* what) {
  RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE || !gEmbreeError.empty()) {
    std::string msg =
        gEmbreeError.empty() ? fmt::format("Embree error {}", static_cast<int>(err)) : gEmbreeError;
    gEmbreeError.clear();
    throw SceneError(fmt::format("{} failed: {}", what, msg));
  }
}

Vec3 transformPoint(const Imath::M44f& m, const Vec3& p) {
  Vec3 out;
  m.multVecMatrix(p, out);
  return out;
}
// Normals transform by the inverse transpose: callers pass the inverse (world-to-object), which
// they compute once per object or per hit rather than once per normal.
Vec3 transformNormal(const Imath::M44f& inv, const Vec3& n) {
  Vec3 out(inv[0][0] * n.x + inv[0][1] * n.y + inv[0][2] * n.z,
           inv[1][0] * n.x + inv[1][1] * n.y + inv[1][2] * n.z,
           inv[2][0] * n.x + inv[2][1] * n.y + inv[2][2] * n.z);
  return normalizedSafe(out, n);
}

// OBJ files are shared between the frames of a sequence: read once per process.
std::shared_ptr<const ObjModel> cachedObj(const std::filesystem::path& path,
                                          const std::filesystem::path& assetRoot) {
  static std::mutex mutex;
  static std::map<std::string,
                  std::pair<std::filesystem::file_time_type, std::shared_ptr<const ObjModel>>>
      cache;
  std::error_code ec;
  auto mtime = std::filesystem::last_write_time(path, ec);
  std::string key = std::filesystem::absolute(path, ec).string() + '\n' + assetRoot.string();
  {
    std::lock_guard lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end() && it->second.first == mtime) return it->second.second;
  }
  auto model = std::make_shared<const ObjModel>(importObj(path, assetRoot));
  std::lock_guard lock(mutex);
  cache[key] = {mtime, model};
  return model;
}

// An asset must be a regular file beneath the asset root once its links are resolved.
std::filesystem::path resolveAsset(const std::filesystem::path& root, const std::string& rel,
                                   const std::string& field) {
  try {
    return openConfined(root, rel, field).path;
  } catch (const ConfinedPathError& refused) {
    throw SceneError(refused.what());
  }
}

}  // namespace

PreparedFrame::PreparedFrame(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                             int frame)
    : scene_(scene), frame_(frame) {
  validateScene(scene, "scene");
  settings_ = effectiveSettings(scene);
  const auto& tl = scene.timeline();
  double fps = tl.has_fps() ? tl.fps() : 24.0;
  double frameTime = frame / fps;
  shutterOpen_ = frameTime + tl.shutter_open();
  shutterClose_ = frameTime + tl.shutter_close();
  camera_ = std::make_unique<Camera>(scene.camera(), shutterOpen_, shutterClose_);
  background_ = toColor(scene.environment().color());
  buildEnvironment(scene, assetRoot);
  buildMaterials(scene);
  buildObjects(scene, assetRoot);
  buildSurfaceDetail(assetRoot);
  buildLights(scene);
  buildEmbree();
  decideIntegrator(scene);
}

PreparedFrame::~PreparedFrame() {
  if (scene3_) rtcReleaseScene(scene3_);
  for (RTCScene s : instanceScenes_) rtcReleaseScene(s);
  if (device_) rtcReleaseDevice(device_);
}

int PreparedFrame::materialIndex(const std::string& name) const {
  for (size_t i = 0; i < materialNames_.size(); ++i)
    if (materialNames_[i] == name) return static_cast<int>(i);
  return -1;
}

void PreparedFrame::buildMaterials(const v1::Scene& scene) {
  // Index 0 is the default: a neutral grey diffuse for meshes without materials.
  v1::Material def;
  def.set_name("default");
  def.mutable_diffuse()->set_r(0.7);
  def.mutable_diffuse()->set_g(0.7);
  def.mutable_diffuse()->set_b(0.7);
  materials_.push_back(makeMaterial(def));
  materialNames_.push_back("");
  materialSources_.push_back(def);
  materialOwners_.push_back("default material");
  for (int i = 0; i < scene.materials_size(); ++i) {
    const auto& m = scene.materials(i);
    std::string warning;
    materials_.push_back(makeMaterial(m, &warning));
    materialNames_.push_back(m.name());
    materialSources_.push_back(m);
    materialOwners_.push_back(fmt::format("materials[{}] ('{}')", i, m.name()));
    if (!warning.empty()) warnings_.push_back(warning);
  }
}

void PreparedFrame::buildObjects(const v1::Scene& scene, const std::filesystem::path& assetRoot) {
  Imath::Box3f bounds;
  for (int i = 0; i < scene.objects_size(); ++i) {
    const auto& o = scene.objects(i);
    std::string field =
        fmt::format("objects[{}]{}", i, o.name().empty() ? "" : fmt::format(" ('{}')", o.name()));
    ObjectRecord rec;
    rec.name = o.name().empty() ? fmt::format("object{}", i) : o.name();
    int overrideMat = o.material().empty() ? -1 : materialIndex(o.material());
    rec.moving = movesDuring(o, shutterOpen_, shutterClose_);
    // Motion is sampled at evenly spaced shutter times: two steps are exact for translation,
    // rotation and scale get more so the linear interpolation between steps stays close.
    int stepCount = 1;
    if (rec.moving) {
      Imath::M44d a = transformAt(o, shutterOpen_), b = transformAt(o, shutterClose_);
      bool translationOnly = true;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          if (a[r][c] != b[r][c]) translationOnly = false;
      stepCount = translationOnly && o.animation().keyframes_size() == 2 ? 2 : 17;
    }
    for (int s = 0; s < stepCount; ++s) {
      double t = stepCount == 1
                     ? shutterOpen_
                     : shutterOpen_ + (shutterClose_ - shutterOpen_) * s / (stepCount - 1);
      Imath::M44d m = transformAt(o, t);
      Imath::M44f mf;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) mf[r][c] = static_cast<float>(m[r][c]);
      rec.steps.push_back(mf);
    }
    const Imath::M44f& m0 = rec.steps[0];
    rec.worldToObject = m0.inverse();
    auto place = [&](const Vec3& p) { return rec.moving ? p : transformPoint(m0, p); };
    auto addPolygon = [&](const std::vector<Vec3>& verts, int mat) {
      uint32_t base = static_cast<uint32_t>(rec.mesh.positions.size());
      for (const auto& v : verts) rec.mesh.positions.push_back(place(v));
      for (size_t k = 1; k + 1 < verts.size(); ++k) {
        rec.mesh.indices.insert(rec.mesh.indices.end(), {base, base + static_cast<uint32_t>(k),
                                                         base + static_cast<uint32_t>(k + 1)});
        rec.mesh.triangleMaterial.push_back(mat);
      }
    };
    switch (o.shape_case()) {
      case v1::Object::kMesh: {
        auto model = cachedObj(resolveAsset(assetRoot, o.mesh().path(), field + ".mesh.path"),
                               assetRoot);
        // OBJ materials join the scene's list, under "<object>/<mtl name>".
        std::vector<int> objMat(model->materials.size());
        const std::filesystem::path objDir = std::filesystem::path(o.mesh().path()).parent_path();
        for (size_t k = 0; k < model->materials.size(); ++k) {
          std::string warning;
          materials_.push_back(makeMaterial(model->materials[k], &warning));
          materialNames_.push_back(rec.name + "/" + model->materials[k].name());
          // MTL texture paths are relative to the OBJ; rebase them onto the asset root.
          v1::Material source = model->materials[k];
          for (std::string* path :
               {source.mutable_map_kd(), source.mutable_map_ks(), source.mutable_map_ns(),
                source.mutable_bump(), source.mutable_normal_map()})
            if (!path->empty()) *path = (objDir / *path).lexically_normal().string();
          materialSources_.push_back(std::move(source));
          materialOwners_.push_back(fmt::format("{}.mesh '{}' material '{}'", field,
                                                o.mesh().path(), model->materials[k].name()));
          if (!warning.empty()) warnings_.push_back(warning);
          objMat[k] = static_cast<int>(materials_.size() - 1);
        }
        for (const auto& p : model->positions) rec.mesh.positions.push_back(place(p));
        if (!model->normals.empty()) {
          for (const auto& n : model->normals)
            rec.mesh.normals.push_back(rec.moving ? n : transformNormal(rec.worldToObject, n));
        }
        rec.mesh.uvs = model->uvs;
        rec.mesh.indices = model->indices;
        for (int tm : model->triangleMaterial)
          rec.mesh.triangleMaterial.push_back(
              overrideMat >= 0
                  ? overrideMat
                  : (tm >= 0 && tm < static_cast<int>(objMat.size()) ? objMat[tm] : 0));
        break;
      }
      case v1::Object::kQuad: {
        Vec3 c = toVec3(o.quad().corner()), e1 = toVec3(o.quad().edge1()),
             e2 = toVec3(o.quad().edge2());
        addPolygon({c, c + e1, c + e1 + e2, c + e2}, overrideMat);
        rec.mesh.uvs = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
        break;
      }
      case v1::Object::kPolygon: {
        std::vector<Vec3> verts;
        for (const auto& v : o.polygon().vertices()) verts.push_back(toVec3(v));
        addPolygon(verts, overrideMat);
        break;
      }
      case v1::Object::kSphere: {
        rec.kind = ObjectRecord::Kind::kSphere;
        rec.centre = toVec3(o.sphere().center());
        rec.radius = static_cast<float>(o.sphere().radius());
        rec.material = overrideMat;
        if (!rec.moving) {
          // A static sphere is placed in world space; its transform must scale uniformly.
          Vec3 sx(m0[0][0], m0[0][1], m0[0][2]), sy(m0[1][0], m0[1][1], m0[1][2]),
              sz(m0[2][0], m0[2][1], m0[2][2]);
          float lx = sx.length(), ly = sy.length(), lz = sz.length();
          if (std::fabs(lx - ly) > 1e-4f * lx || std::fabs(lx - lz) > 1e-4f * lx)
            throw SceneError(fmt::format("{}.transform: spheres need a uniform scale", field));
          rec.centre = transformPoint(m0, rec.centre);
          rec.radius *= lx;
        }
        break;
      }
      default:
        break;
    }
    // Degenerate triangles (zero area, non-finite) are dropped with a count, never traced.
    if (rec.kind == ObjectRecord::Kind::kMesh) {
      auto& mesh = rec.mesh;
      for (const auto& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          throw SceneError(fmt::format("{}: has a non-finite vertex coordinate", field));
      std::vector<uint32_t> kept;
      std::vector<int> keptMat;
      size_t dropped = 0;
      for (size_t t = 0; t < mesh.triangleMaterial.size(); ++t) {
        const Vec3& a = mesh.positions[mesh.indices[3 * t]];
        const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
        if ((b - a).cross(c - a).length2() <= 0) {
          ++dropped;
          continue;
        }
        kept.insert(kept.end(),
                    {mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]});
        keptMat.push_back(mesh.triangleMaterial[t] < 0 ? 0 : mesh.triangleMaterial[t]);
      }
      if (dropped)
        warnings_.push_back(fmt::format("{}: dropped {} degenerate triangle(s)", field, dropped));
      mesh.indices = std::move(kept);
      mesh.triangleMaterial = std::move(keptMat);
      for (const auto& p : mesh.positions) bounds.extendBy(rec.moving ? transformPoint(m0, p) : p);
    } else {
      Vec3 c = rec.moving ? transformPoint(m0, rec.centre) : rec.centre;
      bounds.extendBy(c - Vec3(rec.radius));
      bounds.extendBy(c + Vec3(rec.radius));
    }
    if (rec.material < 0) rec.material = 0;
    objects_.push_back(std::move(rec));
  }
  if (!bounds.isEmpty()) sceneRadius_ = std::max(1e-30f, 0.5f * bounds.size().length());
}

void PreparedFrame::buildEnvironment(const v1::Scene& scene,
                                     const std::filesystem::path& assetRoot) {
  const auto& env = scene.environment();
  reflectionMapping_ = env.reflection_mapping();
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
  std::filesystem::path file = resolveAsset(assetRoot, env.map(), "environment.map");
  try {
    environmentMap_ = std::make_unique<textures::LatLongEnvironment>(
        textures::LatLongEnvironment::load(file, "environment.map", options));
  } catch (const TextureError& e) {
    throw SceneError(e.what());
  }
  environmentSampled_ = !env.has_as_light() || env.as_light();
}

void PreparedFrame::buildSurfaceDetail(const std::filesystem::path& assetRoot) {
  for (size_t i = 0; i < materials_.size(); ++i) {
    const v1::Material& source = materialSources_[i];
    if (!wantsSurfaceDetail(source)) continue;
    const std::string& owner = materialOwners_[i];
    auto resolve = [&](const std::string& path, const std::string& field) {
      return resolveAsset(assetRoot, path, owner + "." + field);
    };
    auto images = [&]() -> textures::ImageTextures& {
      if (!textures_) textures_ = std::make_unique<textures::ImageTextures>();
      return *textures_;
    };
    surfaceDetails_.push_back(makeSurfaceDetail(source, owner, resolve, images));
    materials_[i].surfaceDetail = static_cast<int>(surfaceDetails_.size() - 1);
  }
  materialSources_.clear();
  materialOwners_.clear();
}

Color PreparedFrame::radiosityReflectivity(int materialIndex) const {
  const Material& m = materials_.at(materialIndex);
  if (!m.hasSurfaceDetail()) return m.diffuse;
  const SurfaceDetail& d = surfaceDetails_[m.surfaceDetail];
  if (d.procedural) return d.proceduralMean * m.diffuseScale;
  if (d.diffuseMap.valid()) return textures_->meanColor(d.diffuseMap) * m.diffuse;
  return m.diffuse;
}

void PreparedFrame::buildLights(const v1::Scene& scene) {
  uint32_t defaultZones = settings_.lightZones;
  for (int i = 0; i < scene.lights_size(); ++i) {
    const auto& l = scene.lights(i);
    int zones = l.zones() ? static_cast<int>(l.zones()) : static_cast<int>(defaultZones);
    // Area lights are also visible geometry with an emissive material.
    auto emitterMaterial = [&](const v1::Rgb& radiance, bool twoSided) {
      Material m;
      m.name = fmt::format("lights[{}]", i);
      m.emission = toColor(radiance);
      m.twoSided = twoSided;
      materials_.push_back(m);
      materialNames_.push_back("");
      return static_cast<int>(materials_.size() - 1);
    };
    ObjectRecord rec;
    rec.name = l.name().empty() ? fmt::format("light{}", i) : l.name();
    rec.steps.push_back(Imath::M44f());
    switch (l.shape_case()) {
      case v1::Light::kPoint:
        lights_.push_back(std::make_unique<PointLight>(toVec3(l.point().position()),
                                                       toColor(l.point().intensity())));
        plan_.pointLights++;
        continue;
      case v1::Light::kSpot:
        lights_.push_back(std::make_unique<SpotLight>(
            toVec3(l.spot().position()), toVec3(l.spot().direction()),
            toColor(l.spot().intensity()), static_cast<float>(l.spot().cone_degrees()),
            static_cast<float>(l.spot().falloff_degrees())));
        plan_.pointLights++;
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
        lights_.push_back(std::make_unique<AreaLight>(s, toColor(l.rect().radiance()),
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
        lights_.push_back(std::make_unique<AreaLight>(s, toColor(l.disk().radiance()),
                                                      l.disk().two_sided(), zones));
        rec.kind = ObjectRecord::Kind::kDisk;
        rec.centre = s.a;
        rec.normal = s.normal;
        rec.radius = s.radius;
        rec.material = emitterMaterial(l.disk().radiance(), l.disk().two_sided());
        break;
      }
      case v1::Light::kSphere: {
        lights_.push_back(std::make_unique<SphereLight>(toVec3(l.sphere().center()),
                                                        static_cast<float>(l.sphere().radius()),
                                                        toColor(l.sphere().radiance())));
        rec.kind = ObjectRecord::Kind::kSphere;
        rec.centre = toVec3(l.sphere().center());
        rec.radius = static_cast<float>(l.sphere().radius());
        rec.material = emitterMaterial(l.sphere().radiance(), false);
        break;
      }
      default:
        continue;
    }
    plan_.areaLights++;
    rec.emittersSampled = true;
    objects_.push_back(std::move(rec));
  }
  // Emissive triangles of meshes become triangle area lights (moving ones at shutter open).
  // (Only the scene's objects: the geometry of the lights above comes after them.)
  for (int oi = 0; oi < scene.objects_size(); ++oi) {
    auto& rec = objects_[oi];
    if (rec.kind != ObjectRecord::Kind::kMesh) continue;
    size_t emissive = 0;
    for (int m : rec.mesh.triangleMaterial)
      if (materials_[m].isEmissive()) ++emissive;
    if (!emissive) continue;
    rec.emittersSampled = true;
    int zonesPerTriangle =
        std::max<int>(1, static_cast<int>(defaultZones / std::max<size_t>(1, emissive)));
    for (size_t t = 0; t < rec.mesh.triangleMaterial.size(); ++t) {
      const Material& m = materials_[rec.mesh.triangleMaterial[t]];
      if (!m.isEmissive()) continue;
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
      lights_.push_back(std::make_unique<AreaLight>(s, m.emission, m.twoSided, zonesPerTriangle));
      plan_.areaLights++;
    }
  }
  float acc = 0;
  for (const auto& l : lights_) {
    acc += std::max(0.0f, l->power());
    lightCdf_.push_back(acc);
  }
}

void PreparedFrame::buildEmbree() {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw SceneError("cannot create the Embree device");
  rtcSetDeviceErrorFunction(device_, embreeErrorCallback, nullptr);
  scene3_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene3_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene3_, RTC_BUILD_QUALITY_HIGH);
  for (size_t i = 0; i < objects_.size(); ++i) {
    const ObjectRecord& rec = objects_[i];
    RTCGeometry g = nullptr;
    if (rec.kind == ObjectRecord::Kind::kMesh) {
      if (rec.mesh.indices.empty()) continue;
      g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                              RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                              rec.mesh.positions.size()));
      for (size_t k = 0; k < rec.mesh.positions.size(); ++k) {
        vb[3 * k] = rec.mesh.positions[k].x;
        vb[3 * k + 1] = rec.mesh.positions[k].y;
        vb[3 * k + 2] = rec.mesh.positions[k].z;
      }
      uint32_t* ib = static_cast<uint32_t*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(uint32_t), rec.mesh.indices.size() / 3));
      std::copy(rec.mesh.indices.begin(), rec.mesh.indices.end(), ib);
    } else {
      bool disk = rec.kind == ObjectRecord::Kind::kDisk;
      g = rtcNewGeometry(
          device_, disk ? RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT : RTC_GEOMETRY_TYPE_SPHERE_POINT);
      float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
      vb[0] = rec.centre.x;
      vb[1] = rec.centre.y;
      vb[2] = rec.centre.z;
      vb[3] = rec.radius;
      if (disk) {
        float* nb = static_cast<float*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 1));
        nb[0] = rec.normal.x;
        nb[1] = rec.normal.y;
        nb[2] = rec.normal.z;
      }
    }
    rtcCommitGeometry(g);
    if (!rec.moving) {
      rtcAttachGeometryByID(scene3_, g, static_cast<unsigned>(i));
      rtcReleaseGeometry(g);
      continue;
    }
    // A moving object: its own scene, instanced with one transform per time step.
    RTCScene inner = rtcNewScene(device_);
    rtcSetSceneFlags(inner, RTC_SCENE_FLAG_ROBUST);
    rtcAttachGeometry(inner, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(inner);
    instanceScenes_.push_back(inner);
    RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, inner);
    rtcSetGeometryTimeStepCount(inst, static_cast<unsigned>(rec.steps.size()));
    for (size_t s = 0; s < rec.steps.size(); ++s) {
      // Imath row-vector matrices are, read in memory order, column-major for column vectors.
      float xfm[16];
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) xfm[4 * r + c] = rec.steps[s][r][c];
      rtcSetGeometryTransform(inst, static_cast<unsigned>(s), RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                              xfm);
    }
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(scene3_, inst, static_cast<unsigned>(i));
    rtcReleaseGeometry(inst);
    plan_.movingObjects++;
  }
  rtcCommitScene(scene3_);
  throwOnEmbreeError(device_, "building the Embree scene");
}

void PreparedFrame::decideIntegrator(const v1::Scene& scene) {
  plan_.cameraMoves = camera_->moves();
  plan_.lensSampling = camera_->hasLens();
  bool anyDiffuse = false;
  for (const auto& o : objects_) {
    if (o.kind == ObjectRecord::Kind::kMesh) {
      for (int m : o.mesh.triangleMaterial)
        if (materials_[m].hasDiffuse()) anyDiffuse = true;
    } else if (materials_[o.material].hasDiffuse()) {
      anyDiffuse = true;
    }
  }
  plan_.needsRadiosity = anyDiffuse && !lights_.empty();
  switch (scene.render().integrator()) {
    case v1::INTEGRATOR_PATH:
      plan_.integrator = IntegratorKind::kPath;
      plan_.notes.push_back("integrator: path (requested)");
      break;
    case v1::INTEGRATOR_RADIOSITY:
      plan_.integrator = IntegratorKind::kRadiosity;
      plan_.notes.push_back("integrator: radiosity (requested)");
      break;
    case v1::INTEGRATOR_HYBRID:
      plan_.integrator = IntegratorKind::kHybrid;
      plan_.notes.push_back("integrator: hybrid (requested)");
      break;
    case v1::INTEGRATOR_DISTRIBUTED:
      plan_.integrator = IntegratorKind::kDistributed;
      plan_.notes.push_back("integrator: distributed (requested)");
      break;
    default:
      plan_.integrator = IntegratorKind::kDistributed;
      plan_.notes.push_back(
          plan_.needsRadiosity
              ? "integrator: distributed (auto; the scene has diffuse interreflection, which "
                "hybrid radiosity would add)"
              : "integrator: distributed (auto; no diffuse interreflection to model)");
  }
  plan_.notes.push_back(
      plan_.movingObjects
          ? fmt::format("motion blur: {} moving object(s) get motion geometry", plan_.movingObjects)
          : "motion blur: nothing moves within the shutter; no motion geometry");
  plan_.notes.push_back(plan_.cameraMoves ? "camera: moves within the shutter"
                                          : "camera: static within the shutter");
  plan_.notes.push_back(plan_.lensSampling ? "lens: thin lens, rays distributed over the aperture"
                                           : "lens: pinhole, no lens samples drawn");
  plan_.notes.push_back(
      fmt::format("lights: {} point/spot (one shadow ray each), {} area "
                  "(zone-stratified shadow rays)",
                  plan_.pointLights, plan_.areaLights));
  const auto& env = scene.environment();
  if (!env.map().empty())
    plan_.notes.push_back(
        fmt::format("environment: map '{}'{}{}", env.map(),
                    environmentSampled_ ? ", importance-sampled as a light (MIS with BSDF rays)"
                                        : ", background only (not sampled as a light)",
                    reflectionMapping_ ? "; reflection mapping for mirror and glass" : ""));
  if (!surfaceDetails_.empty())
    plan_.notes.push_back(
        fmt::format("surface detail: {} textured material(s); camera rays carry differentials for "
                    "filtered lookups",
                    surfaceDetails_.size()));
}

Imath::M44f PreparedFrame::objectToWorldAt(const ObjectRecord& o, float time) const {
  if (o.steps.size() < 2) return o.steps[0];
  // The same linear blend of neighbouring steps that Embree applies to the instance.
  float f = std::clamp(time, 0.0f, 1.0f) * (o.steps.size() - 1);
  size_t s = std::min(static_cast<size_t>(f), o.steps.size() - 2);
  float a = f - s;
  Imath::M44f m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = (1 - a) * o.steps[s][r][c] + a * o.steps[s + 1][r][c];
  return m;
}

std::optional<SurfaceHit> PreparedFrame::intersect(const Ray& ray, float tMax) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = makeEmbreeRayHit(ray.origin, ray.direction, tMax, ray.time);
  rtcIntersect1(scene3_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  unsigned objectId =
      rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
  const ObjectRecord& o = objects_[objectId];
  SurfaceHit hit;
  hit.t = rh.ray.tfar;
  hit.object = static_cast<int>(objectId);
  hit.primitive = static_cast<int>(rh.hit.primID);
  Imath::M44f toWorld, fromWorld;  // at the ray's time, for moving objects only
  if (o.moving) {
    toWorld = objectToWorldAt(o, ray.time);
    fromWorld = toWorld.inverse();
  }
  Vec3 pObj(0, 0, 0), ngObj(0, 0, 1), nsObj(0, 0, 1);
  switch (o.kind) {
    case ObjectRecord::Kind::kMesh: {
      const auto& mesh = o.mesh;
      uint32_t i0 = mesh.indices[3 * hit.primitive], i1 = mesh.indices[3 * hit.primitive + 1],
               i2 = mesh.indices[3 * hit.primitive + 2];
      float u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;
      hit.barycentric = Vec2(u, v);
      const Vec3 &a = mesh.positions[i0], &b = mesh.positions[i1], &c = mesh.positions[i2];
      pObj = a * w + b * u + c * v;
      ngObj = normalizedSafe((b - a).cross(c - a));
      if (!mesh.normals.empty()) {
        nsObj = mesh.normals[i0] * w + mesh.normals[i1] * u + mesh.normals[i2] * v;
        nsObj = normalizedSafe(nsObj, ngObj);
        // The author's normals define the front side.
        Vec3 avg = mesh.normals[i0] + mesh.normals[i1] + mesh.normals[i2];
        if (avg.dot(ngObj) < 0) ngObj = -ngObj;
        if (nsObj.dot(ngObj) < 0) nsObj = ngObj;
      } else {
        nsObj = ngObj;
      }
      if (!mesh.uvs.empty())
        hit.uv = mesh.uvs[i0] * w + mesh.uvs[i1] * u + mesh.uvs[i2] * v;
      else
        hit.uv = Vec2(u, v);
      hit.material = &materials_[mesh.triangleMaterial[hit.primitive]];
      break;
    }
    case ObjectRecord::Kind::kSphere: {
      Vec3 org = ray.origin, dir = ray.direction;
      if (o.moving) {
        fromWorld.multVecMatrix(ray.origin, org);
        fromWorld.multDirMatrix(ray.direction, dir);
      }
      Vec3 local = org + dir * hit.t - o.centre;
      ngObj = normalizedSafe(local);
      pObj = o.centre + ngObj * o.radius;  // projected back onto the surface
      nsObj = ngObj;
      float phi = std::atan2(ngObj.z, ngObj.x);
      hit.uv = Vec2(0.5f + phi / (2 * kPi), std::acos(std::clamp(ngObj.y, -1.0f, 1.0f)) / kPi);
      hit.material = &materials_[o.material];
      break;
    }
    case ObjectRecord::Kind::kDisk: {
      Vec3 q = ray.origin + ray.direction * hit.t;
      pObj = q - o.normal * (q - o.centre).dot(o.normal);
      ngObj = o.normal;
      nsObj = o.normal;
      hit.material = &materials_[o.material];
      break;
    }
  }
  hit.objectP = pObj;
  hit.emitterSampled = o.emittersSampled;
  if (o.moving) {
    hit.p = transformPoint(toWorld, pObj);
    hit.ng = transformNormal(fromWorld, ngObj);
    hit.ns = transformNormal(fromWorld, nsObj);
  } else {
    hit.p = pObj;
    hit.ng = ngObj;
    hit.ns = nsObj;
  }
  hit.frontFace = ray.direction.dot(hit.ng) < 0;
  return hit;
}

float PreparedFrame::offsetFor(const Vec3& p) const {
  // 64 ulps of the largest coordinate, with a floor tied to the scene's size for points near
  // the origin: both scale with the scene, so 1e-4 and 1e6 scenes behave alike.
  return 64.0f * 1.1920929e-7f * maxAbs(p) + 1e-6f * sceneRadius_;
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
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray = makeEmbreeRay(org, dir, tfar, time);
  rtcOccluded1(scene3_, &ctx, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

Color PreparedFrame::background(const Vec3& dir) const {
  return environmentMap_ ? environmentMap_->radiance(dir) : background_;
}

bool PreparedFrame::escapes(const Vec3& from, const Vec3& n, const Vec3& dir, float time) const {
  float side = dir.dot(n) >= 0 ? 1.0f : -1.0f;
  Vec3 org = from + n * (side * offsetFor(from));
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray = makeEmbreeRay(org, dir, std::numeric_limits<float>::infinity(), time);
  rtcOccluded1(scene3_, &ctx, &ray);
  return ray.tfar >= 0;
}

std::vector<PreparedFrame::StaticTriangle> PreparedFrame::staticTriangles() const {
  std::vector<StaticTriangle> out;
  for (size_t i = 0; i < objects_.size(); ++i) {
    const auto& o = objects_[i];
    if (o.kind != ObjectRecord::Kind::kMesh || o.moving) continue;
    for (size_t t = 0; t < o.mesh.triangleMaterial.size(); ++t) {
      StaticTriangle tri;
      for (int k = 0; k < 3; ++k) tri.p[k] = o.mesh.positions[o.mesh.indices[3 * t + k]];
      tri.material = o.mesh.triangleMaterial[t];
      tri.object = static_cast<int>(i);
      tri.primitive = static_cast<int>(t);
      out.push_back(tri);
    }
  }
  return out;
}

}  // namespace tessera
