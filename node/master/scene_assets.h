#pragma once
// The files a scene needs besides itself (OBJ meshes, their MTL libraries and texture maps),
// found once on the master and shipped to workers by content hash.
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

// Throws InvalidJob naming the scene field (or the referring file and line) when a path leaves
// `assetRoot` or a file does not exist. Files are read in pieces, never whole; `cache` (may be
// null) spares reading a file again that was scanned before and has not changed.
std::vector<SceneAsset> collectSceneAssets(const v1::Scene& scene,
                                           const std::filesystem::path& assetRoot,
                                           AssetScanCache* cache = nullptr);

}  // namespace tessera::node
