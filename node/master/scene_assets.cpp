#include "node/master/scene_assets.h"

#include <fmt/format.h>

#include <set>
#include <sstream>

#include "node/common/content_hash.h"
#include "node/common/invalid_job.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

class AssetCollector {
 public:
  explicit AssetCollector(std::filesystem::path root) : root_(std::move(root)) {}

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
    std::string bytes;
    std::filesystem::path file;
    try {
      ConfinedFile opened = openConfined(root_, normal, where);
      file = opened.path;
      bytes = readWhole(opened, where);
    } catch (const ConfinedPathError& refused) {
      throw InvalidJob(where, "asset " + refused.problem);
    }
    assets_.push_back({normal, file, contentHash(bytes), bytes.size()});
    const std::string extension = reference.extension().string();
    if (extension == ".obj" || extension == ".OBJ")
      followReferences(normal, bytes, {"mtllib"}, true);
    if (extension == ".mtl" || extension == ".MTL")
      followReferences(normal, bytes,
                       {"map_Kd", "map_Ks", "map_Ka", "map_Ns", "map_d", "map_bump", "bump",
                        "map_Ke", "disp", "norm"},
                       false);
  }

  std::vector<SceneAsset> take() { return std::move(assets_); }

 private:
  // References in OBJ/MTL files are relative to the referring file. A texture's file name is
  // the last word of the line (options such as "-bm 0.5" come before it); `mtllib` names one or
  // more files (every word), as the OBJ loader reads them.
  void followReferences(const std::string& referrer, const std::string& text,
                        const std::set<std::string>& keywords, bool everyWord) {
    const std::filesystem::path directory = std::filesystem::path(referrer).parent_path();
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      std::istringstream words(line);
      std::string keyword, word, last;
      words >> keyword;
      if (!keywords.count(keyword)) continue;
      const std::string at = fmt::format("{}:{}", referrer, number);
      while (words >> word) {
        if (everyWord) add((directory / word).generic_string(), at);
        last = word;
      }
      if (!everyWord && !last.empty()) add((directory / last).generic_string(), at);
    }
  }

  std::filesystem::path root_;
  std::set<std::string> seen_;
  std::vector<SceneAsset> assets_;
};

}  // namespace

std::vector<SceneAsset> collectSceneAssets(const v1::Scene& scene,
                                           const std::filesystem::path& assetRoot) {
  AssetCollector collector(assetRoot);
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
