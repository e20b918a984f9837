#include "node/master/scene_assets.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

#include "node/common/content_hash.h"
#include "node/common/invalid_job.h"
#include "renderer/scene_error.h"
#include "renderer/scene_files.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

// Reads the file once in 1 MiB pieces, never whole: its hash and its size.
AssetScan scanFile(ConfinedFile& file, const std::string& where) {
  constexpr size_t kPiece = 1 << 20;
  ContentHasher hasher;
  AssetScan scan;
  std::string piece(kPiece, '\0');
  while (true) {
    const ssize_t n = ::read(file.fd.get(), piece.data(), piece.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InvalidJob(where, fmt::format("asset {} cannot be read: {}", file.path.string(),
                                          std::strerror(errno)));
    if (n == 0) break;
    const std::string_view data(piece.data(), static_cast<size_t>(n));
    hasher.update(data);
    scan.size += data.size();
  }
  scan.contentHash = hasher.finish();
  return scan;
}

}  // namespace

std::vector<SceneAsset> collectSceneAssets(const v1::Scene& scene,
                                           const std::filesystem::path& assetRoot,
                                           AssetScanCache* cache) {
  // The renderer's own list, so that workers get exactly the files a render reads.
  std::vector<SceneFile> files;
  try {
    files = sceneFiles(scene, assetRoot, "spec.scene.");
  } catch (const SceneError& e) {
    // The message starts with the field, "spec.scene." included.
    const std::string message = e.what();
    const auto colon = message.find(": ");
    if (colon == std::string::npos) throw InvalidJob("spec.scene", message);
    throw InvalidJob(message.substr(0, colon), message.substr(colon + 2));
  }
  std::vector<SceneAsset> assets;
  for (const auto& f : files) {
    const std::string& where = f.field;
    // Workers lay each file out at the path the scene uses, so that path must be relative and
    // stay below the root as written; the bytes read are those of the file it resolves to.
    const std::filesystem::path reference(f.path);
    if (reference.is_absolute())
      throw InvalidJob(where, fmt::format("'{}' must be relative to the job's asset root", f.path));
    if (f.path == ".." || f.path.rfind("../", 0) == 0)
      throw InvalidJob(where, fmt::format("'{}' leaves the job's asset root", f.path));
    AssetScan scan;
    std::filesystem::path file;
    try {
      ConfinedFile opened = openConfined(assetRoot, f.path, where);
      file = opened.path;
      struct stat info {};
      const bool identified = ::fstat(opened.fd.get(), &info) == 0;
      std::optional<AssetScan> known;
      if (identified && cache) known = cache->find(AssetScanCache::keyOf(info));
      if (known) {
        scan = std::move(*known);
      } else {
        scan = scanFile(opened, where);
        if (identified && cache) cache->add(AssetScanCache::keyOf(info), scan);
      }
    } catch (const ConfinedPathError& refused) {
      throw InvalidJob(where, "asset " + refused.problem);
    }
    assets.push_back({f.path, file, scan.contentHash, scan.size});
  }
  return assets;
}

}  // namespace tessera::node
