// `tessera render` as a user runs it: outputs that other tools read, and clear errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "renderer/image_io/exr_file.h"
#include "tests/support/run_command.h"

namespace tessera {
namespace {
using testing::runTessera;
namespace fs = std::filesystem;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tessera_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

const char* kSmallScene = R"(
camera { position { x: 0 y: 0 z: -3 } look_at { x: 0 y: 0 z: 0 } fov_degrees: 40 width: 24 height: 16 }
materials { name: "white" diffuse { r: 0.8 g: 0.8 b: 0.8 } }
objects { name: "ball" material: "white" sphere { center { x: 0 y: 0 z: 0 } radius: 1 } }
lights { point { position { x: 0 y: 2 z: -2 } intensity { r: 10 g: 10 b: 10 } } }
)";
const char* kRenderBlock = "render { samples_per_pixel: 4 }\n";

TEST_F(RenderCli, WritesAnExrThatExrheaderReadsAndAPngPreview) {
  auto scene = write("s.txtpb", std::string(kSmallScene) + kRenderBlock);
  auto out = dir_ / "out.exr";
  auto png = dir_ / "out.png";
  auto r = runTessera("render " + scene.string() + " -o " + out.string() + " --preview " +
                      png.string() + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  ExrImage img = readExrFile(out);
  EXPECT_EQ(img.image.width, 24);
  EXPECT_EQ(img.image.height, 16);
  EXPECT_TRUE(fs::file_size(png) > 0);
  if (std::system("command -v exrheader > /dev/null 2>&1") == 0) {
    std::string cmd = "exrheader " + out.string() + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string text;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
    EXPECT_EQ(pclose(p), 0);
    EXPECT_NE(text.find("16-bit floating-point"), std::string::npos) << text;
    EXPECT_NE(text.find("dataWindow (type box2i): (0 0) - (23 15)"), std::string::npos) << text;
  }
}

TEST_F(RenderCli, ValuesBeyondHalfRangeGiveAFloatFileWithoutInf) {
  std::string bright = std::string(kSmallScene) + kRenderBlock;
  bright.replace(bright.find("r: 10 g: 10 b: 10"), 17, "r: 1e9 g: 1e9 b: 1e9");
  auto scene = write("bright.txtpb", bright);
  auto out = dir_ / "bright.exr";
  auto r = runTessera("render " + scene.string() + " -o " + out.string() + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("float"), std::string::npos) << r.output;  // the warning
  ExrImage img = readExrFile(out);
  EXPECT_EQ(img.storedType, ExrPixelType::Float);
  float maxV = 0;
  for (float v : img.image.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    maxV = std::max(maxV, v);
  }
  EXPECT_GT(maxV, 65504.0f);
}

TEST_F(RenderCli, MissingSceneFileIsAClearError) {
  auto r =
      runTessera("render " + (dir_ / "nope.txtpb").string() + " -o " + (dir_ / "o.exr").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("nope.txtpb: no such file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.exr"));
}

TEST_F(RenderCli, MalformedSceneNamesTheLine) {
  auto scene = write("bad.txtpb", "camera {\n  fov_degrees: 40\n  width: 10\n  height: {\n}\n");
  auto r = runTessera("render " + scene.string() + " -o " + (dir_ / "o.exr").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("bad.txtpb: line 4"), std::string::npos) << r.output;
}

TEST_F(RenderCli, UnknownFieldIsNamed) {
  auto scene = write("unk.txtpb", std::string(kSmallScene) + "\nrender { sample_count: 3 }\n");
  auto r = runTessera("render " + scene.string() + " -o " + (dir_ / "o.exr").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("sample_count"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 7"), std::string::npos) << r.output;
}

TEST_F(RenderCli, NegativeSampleCountIsRefused) {
  auto scene = write("s.txtpb", std::string(kSmallScene) + kRenderBlock);
  auto r =
      runTessera("render " + scene.string() + " -o " + (dir_ / "o.exr").string() + " --spp -4");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("--spp"), std::string::npos) << r.output;
  auto inFile = write("neg.txtpb", std::string(kSmallScene) + "render { samples_per_pixel: -4 }\n");
  r = runTessera("render " + inFile.string() + " -o " + (dir_ / "o.exr").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("samples_per_pixel"), std::string::npos) << r.output;
}

TEST_F(RenderCli, TargetErrorIsCheckedAndNeedsTheFarm) {
  auto scene = write("s.txtpb", std::string(kSmallScene) + kRenderBlock);
  const std::string render = "render " + scene.string() + " -o " + (dir_ / "o.exr").string();
  auto negative = runTessera(render + " --target-error -0.5");
  EXPECT_NE(negative.exitCode, 0);
  EXPECT_NE(negative.output.find("--target-error: -0.5 must be a finite number > 0"),
            std::string::npos)
      << negative.output;
  auto inProcess = runTessera(render + " --target-error 0.01 --in-process");
  EXPECT_NE(inProcess.exitCode, 0);
  EXPECT_NE(inProcess.output.find("--target-error"), std::string::npos) << inProcess.output;
  auto cap = runTessera(render + " --adaptive-max-spp 64");
  EXPECT_NE(cap.exitCode, 0);
  EXPECT_NE(cap.output.find("--adaptive-max-spp: needs --target-error"), std::string::npos)
      << cap.output;
  auto low = runTessera(render + " --target-error 0.01 --adaptive-max-spp 2");
  EXPECT_NE(low.exitCode, 0);
  EXPECT_NE(low.output.find("spec.adaptive.max_samples_per_pixel"), std::string::npos)
      << low.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.exr"));
  // Accepted on the local farm; plan says what the target means.
  auto ok = runTessera(render + " --target-error 0.05 --adaptive-max-spp 16");
  EXPECT_EQ(ok.exitCode, 0) << ok.output;
  EXPECT_TRUE(fs::exists(dir_ / "o.exr"));
  auto plan = runTessera("plan " + scene.string() + " --target-error 0.05");
  EXPECT_EQ(plan.exitCode, 0) << plan.output;
  EXPECT_NE(plan.output.find("adaptive sampling: every tile first takes 4 samples per pixel"),
            std::string::npos)
      << plan.output;
  EXPECT_NE(plan.output.find("64 samples per pixel (at most 4 extra passes)"), std::string::npos)
      << plan.output;
}

// One set of limits: what the local farm refuses, the in-process renderer refuses too, with the
// same field named, and nothing is written.
TEST_F(RenderCli, LimitsAreTheSameInProcessAndOnTheLocalFarm) {
  auto scene = write("s.txtpb", std::string(kSmallScene) + kRenderBlock);
  const std::string out = (dir_ / "o.exr").string();
  for (const char* mode : {"", " --in-process"}) {
    auto tile = runTessera("render " + scene.string() + " -o " + out + " --tile-size 4" + mode);
    EXPECT_NE(tile.exitCode, 0) << mode;
    EXPECT_NE(tile.output.find("scene.render.tile_size: 4 is outside [8, 1024]"), std::string::npos)
        << mode << tile.output;
    auto spp = runTessera("render " + scene.string() + " -o " + out + " --spp 100000" + mode);
    EXPECT_NE(spp.exitCode, 0) << mode;
    EXPECT_NE(spp.output.find("scene.render.samples_per_pixel: 100000 is outside [1, 65536]"),
              std::string::npos)
        << mode << spp.output;
    auto res = runTessera("render " + scene.string() + " -o " + out + " --res 20000x10" + mode);
    EXPECT_NE(res.exitCode, 0) << mode;
    EXPECT_NE(res.output.find("scene.camera.width: 20000 is outside [1, 16384]"), std::string::npos)
        << mode << res.output;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCli, SemanticErrorsNameTheFieldPath) {
  std::string text = std::string(kSmallScene) + kRenderBlock;
  text += "materials { name: \"glass\" ior: 0.5 }\n";
  auto scene = write("ior.txtpb", text);
  auto r = runTessera("render " + scene.string() + " -o " + (dir_ / "o.exr").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("materials[1].ior must be >= 1"), std::string::npos) << r.output;
}

TEST_F(RenderCli, ObjRendersDirectlyWithCameraFlags) {
  fs::path obj = fs::path(TESSERA_SOURCE_DIR) / "scenes/cornell-box/cornell_box.obj";
  auto out = dir_ / "box.exr";
  auto r = runTessera("render " + obj.string() + " -o " + out.string() +
                      " --look-from 278,273,-800 --look-at 278,273,0 --fov 39.3 --res 16x16 "
                      "--spp 4 --integrator path --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  ExrImage img = readExrFile(out);
  EXPECT_EQ(img.image.width, 16);
  double sum = 0;
  for (float v : img.image.pixels) sum += v;
  EXPECT_GT(sum, 0);
}

TEST_F(RenderCli, NonFiniteCoordinatesAreRefusedNamingTheObject) {
  std::string text = std::string(kSmallScene) + kRenderBlock;
  text +=
      "objects { name: \"broken\" material: \"white\" sphere { center { x: nan y: 0 z: 0 } radius: "
      "1 } }\n";
  auto scene = write("nan.txtpb", text);
  auto r = runTessera("render " + scene.string() + " -o " + (dir_ / "o.exr").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("objects[1] ('broken').sphere.center.x must be a finite number"),
            std::string::npos)
      << r.output;
}

TEST_F(RenderCli, RadiositySnapshotsShowTheProgressiveSolve) {
  fs::path scene = fs::path(TESSERA_SOURCE_DIR) / "scenes/radiosity-cube.txtpb";
  auto snaps = dir_ / "snaps";
  auto r = runTessera("render " + scene.string() + " -o " + (dir_ / "cube.exr").string() +
                      " --res 16x16 --radiosity-snapshots " + snaps.string() +
                      " --snapshot-every 2000 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(snaps)) pngs += e.path().extension() == ".png";
  EXPECT_GE(pngs, 2);
  ExrImage final = readExrFile(dir_ / "cube.exr");
  EXPECT_EQ(final.image.width, 16);
}

// The master logs each registration with the worker's thread count; the local farm's workers
// register as local-0, local-1, ...: their threads add up to --threads.
int registeredThreads(const std::string& log, int* workers) {
  int threads = 0;
  *workers = 0;
  const std::string marker = "registered: local-";
  for (size_t at = log.find(marker); at != std::string::npos; at = log.find(marker, at + 1)) {
    const size_t with = log.find(" with ", at);
    threads += std::stoi(log.substr(with + 6));
    ++*workers;
  }
  return threads;
}

TEST_F(RenderCli, ThreadsMeansThreadsInAllOnTheLocalFarm) {
  auto scene = write("s.txtpb", std::string(kSmallScene) + kRenderBlock);
  auto inProcess = dir_ / "in.exr";
  auto r = runTessera("render " + scene.string() + " -o " + inProcess.string() +
                      " --in-process --threads 2 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const ExrImage reference = readExrFile(inProcess);
  for (const auto& [threads, workers] :
       std::vector<std::pair<int, int>>{{2, 0}, {2, 2}, {3, 2}, {5, 3}, {1, 1}}) {
    auto out = dir_ / ("farm" + std::to_string(threads) + "_" + std::to_string(workers) + ".exr");
    std::string flags = " --threads " + std::to_string(threads);
    if (workers > 0) flags += " --workers " + std::to_string(workers);
    auto farm = runTessera("render " + scene.string() + " -o " + out.string() + flags);
    ASSERT_EQ(farm.exitCode, 0) << farm.output;
    int registered = 0;
    EXPECT_EQ(registeredThreads(farm.output, &registered), threads) << flags << "\n" << farm.output;
    EXPECT_EQ(registered, std::max(workers, 1)) << flags;
    EXPECT_EQ(readExrFile(out).image.pixels, reference.image.pixels) << flags;
  }
}

TEST_F(RenderCli, LocalFarmRefusesMoreWorkersThanThreads) {
  auto scene = write("s.txtpb", std::string(kSmallScene) + kRenderBlock);
  auto out = dir_ / "out.exr";
  auto r =
      runTessera("render " + scene.string() + " -o " + out.string() + " --threads 2 --workers 3");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--workers 3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCli, LocalFarmShipsEnvironmentMapsAndMatchesInProcess) {
  // The local farm's workers get every asset by content hash, the environment map included,
  // and render the same bytes as an in-process render.
  fs::path scene = fs::path(TESSERA_SOURCE_DIR) / "scenes/env_wheel.txtpb";
  auto farm = dir_ / "farm.exr", local = dir_ / "local.exr";
  const std::string flags = " --res 24x16 --spp 4 --quiet";
  auto a = runTessera("render " + scene.string() + " -o " + farm.string() + flags);
  ASSERT_EQ(a.exitCode, 0) << a.output;
  auto b =
      runTessera("render " + scene.string() + " -o " + local.string() + flags + " --in-process");
  ASSERT_EQ(b.exitCode, 0) << b.output;
  ExrImage x = readExrFile(farm), y = readExrFile(local);
  ASSERT_EQ(x.image.pixels.size(), y.image.pixels.size());
  EXPECT_EQ(x.image.pixels, y.image.pixels);
}

}  // namespace
}  // namespace tessera
