#include "renderer/scene_geometry.h"

#include <Imath/ImathBox.h>
#include <fmt/format.h>

#include <map>
#include <mutex>

#include "renderer/obj_import.h"
#include "renderer/proto_conversions.h"
#include "renderer/scene_error.h"
#include "renderer/scene_files.h"
#include "renderer/transforms.h"

namespace tessera {

// OBJ files are shared between the frames of a sequence: read once per process.
std::shared_ptr<const ObjModel> loadObjCached(const std::filesystem::path& path,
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

namespace {

void addSceneMaterials(const v1::Scene& scene, SceneGeometry& g) {
  MaterialTable& t = g.materials;
  // Index 0 is the default: a neutral grey diffuse for meshes without materials.
  v1::Material def;
  def.set_name("default");
  def.mutable_diffuse()->set_r(0.7);
  def.mutable_diffuse()->set_g(0.7);
  def.mutable_diffuse()->set_b(0.7);
  t.materials.push_back(makeMaterial(def));
  t.names.push_back("");
  t.sources.push_back(def);
  t.owners.push_back("default material");
  for (int i = 0; i < scene.materials_size(); ++i) {
    const auto& m = scene.materials(i);
    std::string warning;
    t.materials.push_back(makeMaterial(m, &warning));
    t.names.push_back(m.name());
    t.sources.push_back(m);
    t.owners.push_back(fmt::format("materials[{}] ('{}')", i, m.name()));
    if (!warning.empty()) g.warnings.push_back(warning);
  }
}

void addObjects(const v1::Scene& scene, const std::filesystem::path& assetRoot, double shutterOpen,
                double shutterClose, SceneGeometry& g) {
  MaterialTable& t = g.materials;
  Imath::Box3f bounds;
  for (int i = 0; i < scene.objects_size(); ++i) {
    const auto& o = scene.objects(i);
    std::string field =
        fmt::format("objects[{}]{}", i, o.name().empty() ? "" : fmt::format(" ('{}')", o.name()));
    SceneObject rec;
    rec.name = o.name().empty() ? fmt::format("object{}", i) : o.name();
    int overrideMat = o.material().empty() ? -1 : t.indexOf(o.material());
    rec.moving = movesDuring(o, shutterOpen, shutterClose);
    // Motion is sampled at evenly spaced shutter times: two steps are exact for translation,
    // rotation and scale get more so the linear interpolation between steps stays close.
    int stepCount = 1;
    if (rec.moving) {
      Imath::M44d a = transformAt(o, shutterOpen), b = transformAt(o, shutterClose);
      bool translationOnly = true;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          if (a[r][c] != b[r][c]) translationOnly = false;
      stepCount = translationOnly && o.animation().keyframes_size() == 2 ? 2 : 17;
    }
    for (int s = 0; s < stepCount; ++s) {
      double t = stepCount == 1 ? shutterOpen
                                : shutterOpen + (shutterClose - shutterOpen) * s / (stepCount - 1);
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
        const std::filesystem::path objFile =
            resolveSceneFile(assetRoot, o.mesh().path(), field + ".mesh.path");
        auto model = loadObjCached(objFile, assetRoot);
        g.files.push_back(objFile);
        for (const auto& library : model->mtlLibraries)
          g.files.push_back((objFile.parent_path() / library).lexically_normal());
        // OBJ materials join the scene's list, under "<object>/<mtl name>".
        std::vector<int> objMat(model->materials.size());
        const std::filesystem::path objDir = std::filesystem::path(o.mesh().path()).parent_path();
        for (size_t k = 0; k < model->materials.size(); ++k) {
          std::string warning;
          t.materials.push_back(makeMaterial(model->materials[k], &warning));
          t.names.push_back(rec.name + "/" + model->materials[k].name());
          // MTL texture paths are relative to the OBJ; rebase them onto the asset root.
          v1::Material source = model->materials[k];
          for (std::string* path : mutableMaterialFiles(source))
            if (!path->empty()) *path = (objDir / *path).lexically_normal().string();
          t.sources.push_back(std::move(source));
          t.owners.push_back(fmt::format("{}.mesh '{}' material '{}'", field, o.mesh().path(),
                                         model->materials[k].name()));
          if (!warning.empty()) g.warnings.push_back(warning);
          objMat[k] = static_cast<int>(t.materials.size() - 1);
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
        rec.kind = SceneObject::Kind::kSphere;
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
    if (rec.kind == SceneObject::Kind::kMesh) {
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
        g.warnings.push_back(fmt::format("{}: dropped {} degenerate triangle(s)", field, dropped));
      mesh.indices = std::move(kept);
      mesh.triangleMaterial = std::move(keptMat);
      for (const auto& p : mesh.positions) bounds.extendBy(rec.moving ? transformPoint(m0, p) : p);
    } else {
      Vec3 c = rec.moving ? transformPoint(m0, rec.centre) : rec.centre;
      bounds.extendBy(c - Vec3(rec.radius));
      bounds.extendBy(c + Vec3(rec.radius));
    }
    if (rec.material < 0) rec.material = 0;
    g.objects.push_back(std::move(rec));
  }
  if (!bounds.isEmpty()) g.sceneRadius = std::max(1e-30f, 0.5f * bounds.size().length());
}

}  // namespace

int MaterialTable::indexOf(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

SceneGeometry buildSceneGeometry(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                                 double shutterOpen, double shutterClose) {
  SceneGeometry g;
  addSceneMaterials(scene, g);
  addObjects(scene, assetRoot, shutterOpen, shutterClose, g);
  return g;
}

std::vector<Vec3> orientedFaceNormals(const Mesh& mesh) {
  std::vector<Vec3> normals(mesh.indices.size() / 3);
  for (size_t t = 0; t < normals.size(); ++t) {
    const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                   i2 = mesh.indices[3 * t + 2];
    const Vec3 &a = mesh.positions[i0], &b = mesh.positions[i1], &c = mesh.positions[i2];
    Vec3 ng = normalizedSafe((b - a).cross(c - a));
    if (!mesh.normals.empty()) {
      // The author's normals define the front side.
      Vec3 avg = mesh.normals[i0] + mesh.normals[i1] + mesh.normals[i2];
      if (avg.dot(ng) < 0) ng = -ng;
    }
    normals[t] = ng;
  }
  return normals;
}

Imath::M44f objectToWorldAt(const SceneObject& o, float time) {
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

}  // namespace tessera
