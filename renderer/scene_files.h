#pragma once
// The files a scene needs besides itself, found in one place: OBJ meshes, the MTL libraries they
// read, the image maps of the scene's and the MTL's materials, and the environment map. The
// renderer checks them before building a frame and the farm ships them to workers.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tessera/v1/scene.pb.h"

namespace tessera {

// Why the scene needs a file: an OBJ mesh, an MTL library an OBJ reads, an image map of a
// material (the scene's or an MTL's), or the environment map.
enum class SceneFileRole { Obj, Mtl, Texture, Environment };

struct SceneFile {
  std::string path;            // as the scene names it (relative to the root), normalised, '/'
  std::filesystem::path file;  // the file it resolves to, beneath the root
  std::string field;           // what names it, e.g. "objects[0].mesh.path"
  SceneFileRole role = SceneFileRole::Obj;  // of its first naming
};

// Each file once, in the order first named. Throws SceneError naming the field when a path
// leaves `root` once its links are resolved, or names no regular file
// (renderer/util/confined_path.h). `fieldPrefix` comes before every field named (the farm's
// "spec.scene.").
std::vector<SceneFile> sceneFiles(const v1::Scene& scene, const std::filesystem::path& root,
                                  const std::string& fieldPrefix = "");

// `relative` (a path the scene names), resolved, beneath `root`. Throws SceneError naming `field`
// when the path leaves the root or names no regular file.
std::filesystem::path resolveSceneFile(const std::filesystem::path& root,
                                       const std::string& relative, const std::string& field);

// A material's fields that name image files: (field name, path), empty paths included.
std::vector<std::pair<const char*, const std::string*>> materialFiles(const v1::Material& m);
std::vector<std::string*> mutableMaterialFiles(v1::Material& m);

}  // namespace tessera
