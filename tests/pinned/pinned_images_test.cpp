// Every sample scene rendered small and compared, pixel for pixel, against a digest recorded
// in pinned_digests.txt: a refactoring that must not change images proves it here. A change
// that is meant to alter pixels regenerates the file (see README.md) in a commit of its own.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "renderer/image_io/exr_content_digest.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/scene_loader.h"
#include "tests/support/run_command.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

// One pinned render: a scene of the repository and the flags that keep it small. The flags
// also pick integrators the scene would not choose by itself, so that each one is pinned.
struct PinnedRender {
  std::string name;   // key in pinned_digests.txt
  std::string scene;  // relative to the source tree
  std::string flags;
  // Radiosity settings merged into the scene (text format), so that a solve takes a fraction
  // of a second instead of the scene's own fine mesh; empty: the scene as it is.
  std::string radiosity = {};
};

// Patches about a fifth of each scene's size, few hemicube pixels, an early stop.
constexpr const char* kCoarseCornell =
    "patch_size: 110 hemicube_resolution: 32 shooting_threshold: 0.05";
constexpr const char* kCoarseCube =
    "patch_size: 0.2 hemicube_resolution: 32 shooting_threshold: 0.05";

const std::vector<PinnedRender>& pinnedRenders() {
  static const std::vector<PinnedRender> renders = {
      {"cornell-box", "scenes/cornell-box/cornell_box.txtpb", "--res 40x40 --spp 4"},
      {"cornell-box-path", "scenes/cornell-box/cornell_box.txtpb",
       "--res 32x32 --spp 4 --integrator path"},
      {"cornell-box-radiosity", "scenes/cornell-box/cornell_box.txtpb",
       "--res 32x32 --spp 1 --integrator radiosity", kCoarseCornell},
      {"cornell-box-hybrid", "scenes/cornell-box/cornell_box.txtpb",
       "--res 32x32 --spp 4 --integrator hybrid", kCoarseCornell},
      {"depth-of-field", "scenes/depth-of-field.txtpb", "--res 48x32 --spp 4"},
      {"distributed-effects", "scenes/distributed-effects.txtpb", "--res 48x32 --spp 4"},
      {"env_wheel", "scenes/env_wheel.txtpb", "--res 48x32 --spp 4"},
      {"motion-blur-frame3", "scenes/motion-blur.txtpb", "--res 48x32 --spp 4 --frame 3"},
      {"radiosity-cube", "scenes/radiosity-cube.txtpb", "--res 40x40 --spp 4", kCoarseCube},
      {"rooms-glow-floor", "scenes/rooms/glow_floor.txtpb", "--res 32x32 --spp 4"},
      {"rooms-tall-room", "scenes/rooms/tall_room.txtpb", "--res 32x32 --spp 4"},
      {"rooms-wide-room", "scenes/rooms/wide_room.txtpb", "--res 32x32 --spp 4"},
      {"spheres-point-lights", "scenes/spheres-point-lights.txtpb", "--res 48x32 --spp 4"},
      {"tex_cylinder", "scenes/tex_cylinder.txtpb", "--res 48x32 --spp 4"},
      {"tex_orange_raisin", "scenes/tex_orange_raisin.txtpb", "--res 48x32 --spp 4"},
      {"tex_solids_cut", "scenes/tex_solids_cut.txtpb", "--res 48x32 --spp 4"},
  };
  return renders;
}

const fs::path kDigestFile = fs::path(TESSERA_SOURCE_DIR) / "tests/pinned/pinned_digests.txt";

// "name digest" per line; '#' starts a comment.
std::map<std::string, std::string> readDigests() {
  std::map<std::string, std::string> out;
  std::ifstream in(kDigestFile);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name, digest;
    if (words >> name >> digest) out[name] = digest;
  }
  return out;
}

bool regenerating() {
  const char* v = std::getenv("TESSERA_REGENERATE_PINS");
  return v && std::string(v) == "1";
}

// Renders in-process (the farm's own test compares farm and in-process pixels) and returns the
// digest of the EXR's windows, channels and stored values.
// The scene file to render: the repository's own, or a copy of its folder's files (the assets
// it names sit beside it) with the scene's radiosity settings changed.
fs::path sceneToRender(const PinnedRender& r, const fs::path& dir) {
  fs::path source = fs::path(TESSERA_SOURCE_DIR) / r.scene;
  if (r.radiosity.empty()) return source;
  fs::path copy = dir / (r.name + "_scene");
  fs::create_directories(copy);
  for (const auto& e : fs::directory_iterator(source.parent_path()))
    if (e.is_regular_file()) fs::copy_file(e.path(), copy / e.path().filename());
  v1::Scene scene = loadSceneFile(source);
  EXPECT_TRUE(google::protobuf::TextFormat::MergeFromString(
      r.radiosity, scene.mutable_render()->mutable_radiosity()))
      << r.radiosity;
  std::string text;
  google::protobuf::TextFormat::PrintToString(scene, &text);
  fs::path file = copy / source.filename();
  std::ofstream(file) << text;
  return file;
}

std::string renderDigest(const PinnedRender& r, const fs::path& dir) {
  fs::path out = dir / (r.name + ".exr");
  auto result = testing::runTessera("render " + sceneToRender(r, dir).string() + " -o " +
                                    out.string() + " " + r.flags + " --in-process --quiet");
  EXPECT_EQ(result.exitCode, 0) << r.name << ": " << result.output;
  if (result.exitCode != 0) return {};
  return digestToHex(exrContentDigest(readExrFile(out)));
}

class PinnedImages : public ::testing::TestWithParam<PinnedRender> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tessera_pinned_" + std::to_string(::getpid()) + "_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(PinnedImages, MatchRecordedDigest) {
  if (regenerating()) GTEST_SKIP() << "regenerating (see RegenerateAll)";
  const auto digests = readDigests();
  auto it = digests.find(GetParam().name);
  ASSERT_NE(it, digests.end()) << GetParam().name << " has no digest in " << kDigestFile
                               << "; regenerate it (tests/pinned/README.md)";
  EXPECT_EQ(renderDigest(GetParam(), dir_), it->second)
      << GetParam().name << " (" << GetParam().scene << " " << GetParam().flags
      << ") renders different pixels from the recorded ones";
}

INSTANTIATE_TEST_SUITE_P(SampleScenes, PinnedImages, ::testing::ValuesIn(pinnedRenders()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// Every pinned render is listed, and every listed digest belongs to a pinned render, so a scene
// added to scenes/ or dropped from the list cannot go unnoticed.
TEST(PinnedImageList, CoversEverySampleSceneAndNoStaleDigests) {
  std::set<std::string> pinnedScenes;
  for (const auto& r : pinnedRenders()) pinnedScenes.insert(r.scene);
  for (const auto& e : fs::recursive_directory_iterator(fs::path(TESSERA_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".txtpb") continue;
    std::string rel = fs::relative(e.path(), TESSERA_SOURCE_DIR).string();
    EXPECT_TRUE(pinnedScenes.count(rel)) << rel << " is not pinned";
  }
  if (regenerating()) return;
  std::set<std::string> names;
  for (const auto& r : pinnedRenders()) names.insert(r.name);
  for (const auto& [name, digest] : readDigests())
    EXPECT_TRUE(names.count(name)) << "stale digest " << name << " in " << kDigestFile;
}

// TESSERA_REGENERATE_PINS=1: renders everything and rewrites pinned_digests.txt.
TEST(PinnedImageList, RegenerateAll) {
  if (!regenerating()) GTEST_SKIP() << "set TESSERA_REGENERATE_PINS=1 to rewrite the digests";
  fs::path dir = fs::temp_directory_path() / ("tessera_pinned_regen_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ostringstream text;
  text << "# Digests of tests/pinned/pinned_images_test.cpp's renders (exrContentDigest of the\n"
          "# EXR). Regenerate with tests/pinned/regenerate.sh, in a commit of its own.\n";
  for (const auto& r : pinnedRenders()) {
    std::string digest = renderDigest(r, dir);
    ASSERT_FALSE(digest.empty()) << r.name;
    text << r.name << " " << digest << "\n";
  }
  fs::remove_all(dir);
  std::ofstream(kDigestFile) << text.str();
}

}  // namespace
}  // namespace tessera
