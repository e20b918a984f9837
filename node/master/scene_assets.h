#pragma once
// The files a scene needs besides itself (renderer/scene_files.h: OBJ meshes, their MTL
// libraries, image maps, the environment map), found once on the master and shipped to workers
// by content hash.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "node/master/asset_scan_cache.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct SceneAsset {
  std::string path;            // relative to the job's asset root, as the scene refers to it
  std::filesystem::path file;  // where the master reads it
  std::string contentHash;
  uint64_t size = 0;
};

// Throws InvalidJob naming the scene field when a path leaves `assetRoot` or a file does not
// exist. Files are hashed in pieces, never read whole; `cache` (may be null) spares reading a
// file again that was hashed before and has not changed.
std::vector<SceneAsset> collectSceneAssets(const v1::Scene& scene,
                                           const std::filesystem::path& assetRoot,
                                           AssetScanCache* cache = nullptr);

}  // namespace tessera::node
