#include "node/cli/asset_upload.h"

#include <set>

#include "node/cli/hashed_scene_files.h"

namespace tessera::node {

std::vector<v1::AssetRef> uploadSceneAssets(FarmClient& client, const v1::Scene& scene,
                                            const std::filesystem::path& sceneDirectory,
                                            UploadReport* report) {
  std::vector<v1::AssetRef> assets;
  std::vector<std::filesystem::path> files;
  std::vector<std::string> hashes;
  // Every file is listed and hashed before the master is asked anything, so a bad scene is
  // refused here before a byte goes up.
  for (HashedSceneFile& needed : hashSceneFiles(scene, sceneDirectory)) {
    v1::AssetRef ref;
    ref.set_path(needed.file.path);
    ref.set_content_hash(needed.hash.contentHash);
    ref.set_size(needed.hash.size);
    assets.push_back(std::move(ref));
    files.push_back(needed.file.file);
    hashes.push_back(needed.hash.contentHash);
  }
  UploadReport local;
  UploadReport& counts = report ? *report : local;
  counts.files = static_cast<int>(assets.size());
  if (assets.empty()) return assets;
  const std::vector<std::string> missing = client.findMissingAssets(hashes);
  const std::set<std::string> wanted(missing.begin(), missing.end());
  std::set<std::string> sent;
  for (size_t i = 0; i < assets.size(); ++i) {
    const std::string& hash = assets[i].content_hash();
    if (!wanted.count(hash) || !sent.insert(hash).second) continue;
    client.uploadAsset(hash, files[i], assets[i].size());
    counts.uploaded++;
    counts.bytesUploaded += assets[i].size();
  }
  return assets;
}

}  // namespace tessera::node
