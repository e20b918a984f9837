#include "node/master/scene_assets.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "node/common/confined_path.h"
#include "node/common/content_hash.h"
#include "node/common/invalid_job.h"

namespace tessera::node {
namespace {

std::string readWhole(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), {});
}

class AssetCollector {
 public:
  explicit AssetCollector(std::filesystem::path root) : root_(std::move(root)) {}

  // Adds `relative` (to the asset root) and whatever it refers to.
  void add(const std::string& relative, const std::string& where) {
    const std::filesystem::path file = confinedPath(root_, relative, where);
    const std::string normal = file.lexically_relative(root_).generic_string();
    if (!seen_.insert(normal).second) return;
    if (!std::filesystem::is_regular_file(file))
      throw InvalidJob(where, fmt::format("asset '{}' not found under the asset root", relative));
    std::string bytes = readWhole(file);
    assets_.push_back({normal, file, contentHash(bytes), bytes.size()});
    const std::string extension = file.extension().string();
    if (extension == ".obj" || extension == ".OBJ") followReferences(normal, bytes, {"mtllib"});
    if (extension == ".mtl" || extension == ".MTL")
      followReferences(normal, bytes,
                       {"map_Kd", "map_Ks", "map_Ka", "map_Ns", "map_d", "map_bump", "bump",
                        "map_Ke", "disp", "norm"});
  }

  std::vector<SceneAsset> take() { return std::move(assets_); }

 private:
  // References in OBJ/MTL files are relative to the referring file; the file name is the last
  // word of the line (options such as "-bm 0.5" come before it).
  void followReferences(const std::string& referrer, const std::string& text,
                        const std::set<std::string>& keywords) {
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
      while (words >> word) last = word;
      if (last.empty()) continue;
      add((directory / last).generic_string(), fmt::format("{}:{}", referrer, number));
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
