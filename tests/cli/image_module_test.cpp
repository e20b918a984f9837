// The image module (tessera_oiio.so) as the real binary loads it: scenes with image files render
// through it, in-process and on the local farm; scenes without need it not; a missing or broken
// module is a clear error naming the file, where it was looked for and dlerror(), never a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/image_io/exr_file.h"
#include "tests/support/run_command.h"

namespace tessera {
namespace {
using testing::runTessera;
namespace fs = std::filesystem;

class ImageModule : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tessera_image_module_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ::unsetenv("TESSERA_MODULE_DIR");
    fs::remove_all(dir_);
  }
  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // A ball whose diffuse map is a pure red 8-bit PPM (decoded from sRGB: red 1, green 0).
  fs::path texturedScene() {
    std::string ppm = "P6\n4 4\n255\n";
    for (int i = 0; i < 16; ++i) ppm += std::string("\xff\x00\x00", 3);
    write("red.ppm", ppm);
    return write("textured.txtpb", R"(
camera { position { x: 0 y: 0 z: -3 } look_at { x: 0 y: 0 z: 0 } fov_degrees: 40 width: 24 height: 16 }
materials { name: "red" diffuse { r: 0.8 g: 0.8 b: 0.8 } map_kd: "red.ppm" }
objects { name: "ball" material: "red" sphere { center { x: 0 y: 0 z: 0 } radius: 1 } }
lights { point { position { x: 0 y: 2 z: -2 } intensity { r: 10 g: 10 b: 10 } } }
render { samples_per_pixel: 4 }
)");
  }
  fs::path dir_;
};

// The ball's centre pixel is lit and red only: the map was read and filtered.
void expectRedBall(const fs::path& exr) {
  ExrImage img = readExrFile(exr);
  ASSERT_EQ(img.image.width, 24);
  const size_t centre = (static_cast<size_t>(8) * 24 + 12) * 3;
  const float r = img.image.pixels[centre], g = img.image.pixels[centre + 1],
              b = img.image.pixels[centre + 2];
  EXPECT_GT(r, 0.05f);
  EXPECT_LT(g, 1e-3f * r);
  EXPECT_LT(b, 1e-3f * r);
}

TEST_F(ImageModule, TexturedSceneRendersThroughTheModuleInProcessAndOnTheLocalFarm) {
  const fs::path scene = texturedScene();
  const fs::path local = dir_ / "local.exr", farm = dir_ / "farm.exr";
  auto a =
      runTessera("render " + scene.string() + " -o " + local.string() + " --in-process --quiet");
  ASSERT_EQ(a.exitCode, 0) << a.output;
  expectRedBall(local);
  auto b = runTessera("render " + scene.string() + " -o " + farm.string() + " --quiet");
  ASSERT_EQ(b.exitCode, 0) << b.output;
  EXPECT_EQ(readExrFile(farm).image.pixels, readExrFile(local).image.pixels);
}

TEST_F(ImageModule, MissingModuleNamesTheFileTheDirectoriesAndDlerror) {
  const fs::path scene = texturedScene();
  const fs::path empty = dir_ / "no-modules-here";
  fs::create_directories(empty);
  ::setenv("TESSERA_MODULE_DIR", empty.c_str(), 1);
  for (const std::string mode : {" --in-process", ""}) {
    const fs::path out = dir_ / "out.exr";
    auto r = runTessera("render " + scene.string() + " -o " + out.string() + mode + " --quiet");
    EXPECT_GT(r.exitCode, 0) << mode << r.output;
    EXPECT_LT(r.exitCode, 128) << mode << " (a signal) " << r.output;
    EXPECT_NE(r.output.find("tessera_oiio.so"), std::string::npos) << mode << r.output;
    EXPECT_NE(r.output.find("looked in: " + empty.string()), std::string::npos) << mode << r.output;
    EXPECT_NE(r.output.find("dlerror: "), std::string::npos) << mode << r.output;
    EXPECT_NE(r.output.find("red.ppm"), std::string::npos) << mode << r.output;
    EXPECT_FALSE(fs::exists(out)) << mode;
  }
}

TEST_F(ImageModule, BrokenModuleFileIsAnErrorWithDlerrorNotACrash) {
  const fs::path scene = texturedScene();
  const fs::path modules = dir_ / "modules";
  fs::create_directories(modules);
  std::ofstream(modules / "tessera_oiio.so") << "not an ELF file\n";
  ::setenv("TESSERA_MODULE_DIR", modules.c_str(), 1);
  const fs::path out = dir_ / "out.exr";
  auto r = runTessera("render " + scene.string() + " -o " + out.string() + " --in-process --quiet");
  EXPECT_GT(r.exitCode, 0) << r.output;
  EXPECT_LT(r.exitCode, 128) << r.output;
  // dlerror() names the file it could not map.
  EXPECT_NE(r.output.find((modules / "tessera_oiio.so").string() + ":"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ImageModule, ScenesWithoutImageFilesNeedNoModule) {
  const fs::path empty = dir_ / "no-modules-here";
  fs::create_directories(empty);
  ::setenv("TESSERA_MODULE_DIR", empty.c_str(), 1);
  const fs::path scene = write("plain.txtpb", R"(
camera { position { x: 0 y: 0 z: -3 } look_at { x: 0 y: 0 z: 0 } fov_degrees: 40 width: 24 height: 16 }
materials { name: "white" diffuse { r: 0.8 g: 0.8 b: 0.8 } }
objects { name: "ball" material: "white" sphere { center { x: 0 y: 0 z: 0 } radius: 1 } }
lights { point { position { x: 0 y: 2 z: -2 } intensity { r: 10 g: 10 b: 10 } } }
render { samples_per_pixel: 4 }
)");
  for (const std::string mode : {" --in-process", ""}) {
    const fs::path out = dir_ / "out.exr";
    auto r = runTessera("render " + scene.string() + " -o " + out.string() + mode + " --quiet");
    ASSERT_EQ(r.exitCode, 0) << mode << r.output;
    EXPECT_TRUE(fs::exists(out)) << mode;
    fs::remove(out);
  }
}

}  // namespace
}  // namespace tessera
