#include "node/cli/hashed_scene_files.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "node/common/content_hash.h"

namespace tessera::node {

HashedFile hashFile(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream)
    throw std::runtime_error(
        fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
  ContentHasher hasher;
  HashedFile hashed;
  std::string buffer(1u << 20, '\0');
  while (stream) {
    stream.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<size_t>(stream.gcount());
    hasher.update(std::string_view(buffer.data(), got));
    hashed.size += got;
  }
  if (stream.bad()) throw std::runtime_error(fmt::format("{}: read error", file.string()));
  hashed.contentHash = hasher.finish();
  return hashed;
}

std::vector<HashedSceneFile> hashSceneFiles(const v1::Scene& scene,
                                            const std::filesystem::path& root) {
  std::vector<HashedSceneFile> hashed;
  for (SceneFile& file : sceneFiles(scene, root)) {
    HashedFile hash = hashFile(file.file);
    hashed.push_back({std::move(file), std::move(hash)});
  }
  return hashed;
}

const char* roleName(SceneFileRole role) {
  switch (role) {
    case SceneFileRole::Obj:
      return "obj";
    case SceneFileRole::Mtl:
      return "mtl";
    case SceneFileRole::Texture:
      return "texture";
    case SceneFileRole::Environment:
      return "environment";
  }
  return "?";
}

}  // namespace tessera::node
