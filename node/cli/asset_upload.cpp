#include "node/cli/asset_upload.h"

#include <fmt/format.h>

#include <fstream>
#include <set>

#include "node/common/content_hash.h"
#include "renderer/scene_files.h"

namespace tessera::node {
namespace {

std::pair<std::string, uint64_t> hashAndSize(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
  ContentHasher hasher;
  uint64_t size = 0;
  std::string buffer(1u << 20, '\0');
  while (stream) {
    stream.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<size_t>(stream.gcount());
    hasher.update(std::string_view(buffer.data(), got));
    size += got;
  }
  return {hasher.finish(), size};
}

}  // namespace

std::vector<v1::AssetRef> uploadSceneAssets(FarmClient& client, const v1::Scene& scene,
                                            const std::filesystem::path& sceneDirectory,
                                            UploadReport* report) {
  std::vector<v1::AssetRef> assets;
  std::vector<std::filesystem::path> files;
  std::vector<std::string> hashes;
  for (const SceneFile& file : sceneFiles(scene, sceneDirectory)) {
    const auto [hash, size] = hashAndSize(file.file);
    v1::AssetRef ref;
    ref.set_path(file.path);
    ref.set_content_hash(hash);
    ref.set_size(size);
    assets.push_back(std::move(ref));
    files.push_back(file.file);
    hashes.push_back(hash);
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
