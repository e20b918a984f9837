#pragma once
// The files a scene needs (the one list, renderer/scene_files.h), each with its size and its
// content hash as the master's asset store keys it: what `tessera scene-files` prints and what
// `tessera submit` uploads.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "renderer/scene_files.h"

namespace tessera::node {

struct HashedFile {
  std::string contentHash;  // lower-case hex SHA-256 (node/common/content_hash.h)
  uint64_t size = 0;
};

struct HashedSceneFile {
  SceneFile file;
  HashedFile hash;
};

// Reads the file once. Throws std::runtime_error naming it when it cannot be read.
HashedFile hashFile(const std::filesystem::path& file);

// sceneFiles(scene, root), hashed. Throws SceneError naming the scene field of a bad file.
std::vector<HashedSceneFile> hashSceneFiles(const v1::Scene& scene,
                                            const std::filesystem::path& root);

// "obj", "mtl", "texture" or "environment".
const char* roleName(SceneFileRole role);

}  // namespace tessera::node
