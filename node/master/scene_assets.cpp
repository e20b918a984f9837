#include "node/master/scene_assets.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <set>
#include <sstream>

#include "node/common/content_hash.h"
#include "node/common/invalid_job.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

const std::set<std::string> kObjKeywords = {"mtllib"};
const std::set<std::string> kMtlKeywords = {"map_Kd",   "map_Ks", "map_Ka", "map_Ns", "map_d",
                                            "map_bump", "bump",   "map_Ke", "disp",   "norm"};

std::string firstWord(std::string_view line) {
  const size_t start = line.find_first_not_of(" \t");
  if (start == std::string_view::npos) return {};
  const size_t end = line.find_first_of(" \t\r", start);
  return std::string(line.substr(start, end == std::string_view::npos ? end : end - start));
}

// Reads the file once in 1 MiB pieces: its hash, its size and, when `keywords` is given, the
// lines that start with one of them. Lines longer than 64 KiB name no file and are skipped.
AssetScan scanFile(ConfinedFile& file, const std::set<std::string>* keywords,
                   const std::string& where) {
  constexpr size_t kPiece = 1 << 20, kLongestLine = 64 << 10;
  ContentHasher hasher;
  AssetScan scan;
  std::string piece(kPiece, '\0'), line;
  bool skipping = false;
  int number = 1;
  auto endLine = [&] {
    if (!skipping && keywords && keywords->count(firstWord(line)))
      scan.referenceLines.emplace_back(number, line);
    line.clear();
    skipping = false;
    ++number;
  };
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
    if (!keywords) continue;
    size_t start = 0;
    while (start < data.size()) {
      const size_t newline = data.find('\n', start);
      const size_t end = newline == std::string_view::npos ? data.size() : newline;
      if (!skipping) {
        line.append(data.substr(start, end - start));
        if (line.size() > kLongestLine) {
          skipping = true;
          line.clear();
        }
      }
      if (newline == std::string_view::npos) break;
      endLine();
      start = newline + 1;
    }
  }
  if (!line.empty()) endLine();
  scan.contentHash = hasher.finish();
  return scan;
}

class AssetCollector {
 public:
  AssetCollector(std::filesystem::path root, AssetScanCache* cache)
      : root_(std::move(root)), cache_(cache) {}

  // Adds `relative` (to the asset root) and whatever it refers to. Workers lay the file out at
  // the path the scene uses, so it must be relative and stay below the root as written; the
  // file read is the one it resolves to, beneath the root (links inside the root are fine).
  void add(const std::string& relative, const std::string& where) {
    const std::filesystem::path reference(relative);
    if (reference.is_absolute())
      throw InvalidJob(where,
                       fmt::format("'{}' must be relative to the job's asset root", relative));
    const std::string normal = reference.lexically_normal().generic_string();
    if (normal == ".." || normal.rfind("../", 0) == 0)
      throw InvalidJob(where, fmt::format("'{}' leaves the job's asset root", relative));
    if (!seen_.insert(normal).second) return;
    const std::string extension = reference.extension().string();
    const bool obj = extension == ".obj" || extension == ".OBJ";
    const bool mtl = extension == ".mtl" || extension == ".MTL";
    AssetScan scan;
    std::filesystem::path file;
    try {
      ConfinedFile opened = openConfined(root_, normal, where);
      file = opened.path;
      struct stat info {};
      const bool identified = ::fstat(opened.fd.get(), &info) == 0;
      std::optional<AssetScan> known;
      if (identified && cache_) known = cache_->find(AssetScanCache::keyOf(info));
      if (known) {
        scan = std::move(*known);
      } else {
        scan = scanFile(opened, obj ? &kObjKeywords : mtl ? &kMtlKeywords : nullptr, where);
        if (identified && cache_) cache_->add(AssetScanCache::keyOf(info), scan);
      }
    } catch (const ConfinedPathError& refused) {
      throw InvalidJob(where, "asset " + refused.problem);
    }
    assets_.push_back({normal, file, scan.contentHash, scan.size});
    if (obj || mtl) followReferences(normal, scan.referenceLines, obj);
  }

  std::vector<SceneAsset> take() { return std::move(assets_); }

 private:
  // References in OBJ/MTL files are relative to the referring file. A texture's file name is
  // the last word of the line (options such as "-bm 0.5" come before it); `mtllib` names one or
  // more files (every word), as the OBJ loader reads them.
  void followReferences(const std::string& referrer,
                        const std::vector<std::pair<int, std::string>>& lines, bool everyWord) {
    const std::filesystem::path directory = std::filesystem::path(referrer).parent_path();
    for (const auto& [number, line] : lines) {
      std::istringstream words(line);
      std::string keyword, word, last;
      words >> keyword;
      const std::string at = fmt::format("{}:{}", referrer, number);
      while (words >> word) {
        if (everyWord) add((directory / word).generic_string(), at);
        last = word;
      }
      if (!everyWord && !last.empty()) add((directory / last).generic_string(), at);
    }
  }

  std::filesystem::path root_;
  AssetScanCache* cache_;
  std::set<std::string> seen_;
  std::vector<SceneAsset> assets_;
};

}  // namespace

std::vector<SceneAsset> collectSceneAssets(const v1::Scene& scene,
                                           const std::filesystem::path& assetRoot,
                                           AssetScanCache* cache) {
  AssetCollector collector(assetRoot, cache);
  for (int i = 0; i < scene.objects_size(); ++i)
    if (scene.objects(i).has_mesh())
      collector.add(scene.objects(i).mesh().path(),
                    fmt::format("spec.scene.objects[{}].mesh.path", i));
  // Image maps named in the scene file itself, and the environment map.
  for (int i = 0; i < scene.materials_size(); ++i) {
    const auto& m = scene.materials(i);
    const std::pair<const std::string*, const char*> maps[] = {{&m.map_kd(), "map_kd"},
                                                               {&m.map_ks(), "map_ks"},
                                                               {&m.map_ns(), "map_ns"},
                                                               {&m.bump(), "bump"},
                                                               {&m.normal_map(), "normal_map"}};
    for (const auto& [path, field] : maps)
      if (!path->empty())
        collector.add(*path, fmt::format("spec.scene.materials[{}].{}", i, field));
  }
  if (!scene.environment().map().empty())
    collector.add(scene.environment().map(), "spec.scene.environment.map");
  return collector.take();
}

}  // namespace tessera::node
