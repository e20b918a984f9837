#include "renderer/scene_files.h"

#include <fmt/format.h>

#include <set>

#include "renderer/obj_import.h"
#include "renderer/scene_error.h"
#include "renderer/scene_geometry.h"
#include "renderer/util/confined_path.h"

namespace tessera {

// An asset must be a regular file beneath the asset root once its links are resolved.
std::filesystem::path resolveSceneFile(const std::filesystem::path& root, const std::string& rel,
                                       const std::string& field) {
  try {
    return openConfined(root, rel, field).path;
  } catch (const ConfinedPathError& refused) {
    throw SceneError(refused.what());
  }
}

std::vector<std::pair<const char*, const std::string*>> materialFiles(const v1::Material& m) {
  return {{"map_kd", &m.map_kd()},
          {"map_ks", &m.map_ks()},
          {"map_ns", &m.map_ns()},
          {"bump", &m.bump()},
          {"normal_map", &m.normal_map()}};
}

std::vector<std::string*> mutableMaterialFiles(v1::Material& m) {
  return {m.mutable_map_kd(), m.mutable_map_ks(), m.mutable_map_ns(), m.mutable_bump(),
          m.mutable_normal_map()};
}

namespace {

class FileList {
 public:
  explicit FileList(std::filesystem::path root) : root_(std::move(root)) {}

  std::filesystem::path add(const std::string& relative, const std::string& field,
                            SceneFileRole role) {
    std::filesystem::path file = resolveSceneFile(root_, relative, field);
    std::string path = std::filesystem::path(relative).lexically_normal().generic_string();
    if (seen_.insert(path).second) files_.push_back({path, file, field, role});
    return file;
  }
  std::vector<SceneFile> take() { return std::move(files_); }

 private:
  std::filesystem::path root_;
  std::set<std::string> seen_;
  std::vector<SceneFile> files_;
};

}  // namespace

std::vector<SceneFile> sceneFiles(const v1::Scene& scene, const std::filesystem::path& root,
                                  const std::string& fieldPrefix) {
  FileList list(root);
  for (int i = 0; i < scene.objects_size(); ++i) {
    const auto& o = scene.objects(i);
    if (!o.has_mesh()) continue;
    const std::string field = fmt::format("{}objects[{}]{}", fieldPrefix, i,
                                          o.name().empty() ? "" : fmt::format(" ('{}')", o.name()));
    const std::filesystem::path objFile =
        list.add(o.mesh().path(), field + ".mesh.path", SceneFileRole::Obj);
    std::shared_ptr<const ObjModel> model;
    try {
      model = loadObjCached(objFile, root);
    } catch (const SceneError& e) {  // the OBJ or an MTL library it names: say which object
      throw SceneError(fmt::format("{}.mesh.path: {}", field, e.what()));
    }
    // MTL libraries and their maps are relative to the OBJ, as the geometry rebases them.
    const std::filesystem::path objDir = std::filesystem::path(o.mesh().path()).parent_path();
    for (const auto& library : model->mtlLibraries)
      list.add((objDir / library).lexically_normal().string(),
               fmt::format("{}.mesh '{}' mtllib", field, o.mesh().path()), SceneFileRole::Mtl);
    for (const auto& m : model->materials)
      for (const auto& [name, path] : materialFiles(m))
        if (!path->empty())
          list.add(
              (objDir / *path).lexically_normal().string(),
              fmt::format("{}.mesh '{}' material '{}'.{}", field, o.mesh().path(), m.name(), name),
              SceneFileRole::Texture);
  }
  for (int i = 0; i < scene.materials_size(); ++i) {
    const auto& m = scene.materials(i);
    for (const auto& [name, path] : materialFiles(m))
      if (!path->empty())
        list.add(*path, fmt::format("{}materials[{}] ('{}').{}", fieldPrefix, i, m.name(), name),
                 SceneFileRole::Texture);
  }
  if (!scene.environment().map().empty())
    list.add(scene.environment().map(), fieldPrefix + "environment.map",
             SceneFileRole::Environment);
  return list.take();
}

}  // namespace tessera
