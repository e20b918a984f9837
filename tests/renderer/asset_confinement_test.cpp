// Scene assets (OBJ meshes, their MTL libraries, texture maps, the environment map) are read only
// beneath the scene's asset root, links resolved: a link out of the root is refused by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "renderer/prepared_frame.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

class AssetConfinement : public ::testing::Test {
 protected:
  void SetUp() override {
    base = fs::temp_directory_path() /
           ("tessera-assets-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base);
    root = base / "proj";
    outside = base / "outside";
    fs::create_directories(root / "scripts");
    fs::create_directories(outside);
    const fs::path cornell = fs::path(TESSERA_SOURCE_DIR) / "scenes/cornell-box";
    for (const char* name : {"cornell_box.obj", "cornell_box.mtl", "cornell_box.txtpb"})
      fs::copy_file(cornell / name, root / name);
    fs::copy_file(cornell / "cornell_box.mtl", outside / "cornell_box.mtl");
    fs::copy_file(fs::path(TESSERA_SOURCE_DIR) / "scenes/env_sky.hdr", outside / "sky.hdr");
    scene = loadSceneFile(root / "cornell_box.txtpb");
  }
  void TearDown() override { fs::remove_all(base); }

  std::string refusal(const v1::Scene& s) {
    try {
      PreparedFrame frame(s, root, 0);
      return "";
    } catch (const SceneError& error) {
      return error.what();
    }
  }

  fs::path base, root, outside;
  v1::Scene scene;
};

TEST_F(AssetConfinement, TheUsersOwnAbsolutePathInsideTheRootIsAccepted) {
  scene.mutable_objects(0)->mutable_mesh()->set_path(
      (root / "scripts/../cornell_box.obj").string());
  EXPECT_EQ(refusal(scene), "");
}

TEST_F(AssetConfinement, AnMtllibLinkedOutOfTheRootIsRefused) {
  fs::remove(root / "cornell_box.mtl");
  fs::create_symlink(outside / "cornell_box.mtl", root / "cornell_box.mtl");
  const std::string message = refusal(scene);
  EXPECT_NE(message.find("mtllib cornell_box.mtl"), std::string::npos) << message;
  EXPECT_NE(message.find("through a symbolic link"), std::string::npos) << message;
}

TEST_F(AssetConfinement, AMeshInALinkedFolderIsRefused) {
  fs::copy_file(root / "cornell_box.obj", outside / "cornell_box.obj");
  fs::create_directory_symlink(outside, root / "meshes");
  scene.mutable_objects(0)->mutable_mesh()->set_path("meshes/cornell_box.obj");
  const std::string message = refusal(scene);
  EXPECT_NE(message.find(".mesh.path"), std::string::npos) << message;
  EXPECT_NE(message.find("through a symbolic link"), std::string::npos) << message;
}

TEST_F(AssetConfinement, TextureAndEnvironmentLinksOutOfTheRootAreRefused) {
  fs::create_symlink(outside / "sky.hdr", root / "sky.hdr");
  v1::Scene withEnvironment = scene;
  withEnvironment.mutable_environment()->set_map("sky.hdr");
  std::string message = refusal(withEnvironment);
  EXPECT_NE(message.find("environment.map"), std::string::npos) << message;
  EXPECT_NE(message.find("through a symbolic link"), std::string::npos) << message;

  v1::Scene withTexture = scene;
  auto* textured = withTexture.add_materials();
  textured->set_name("textured");
  textured->mutable_diffuse()->set_r(0.5);
  textured->set_map_kd("sky.hdr");
  message = refusal(withTexture);
  EXPECT_NE(message.find("map_kd"), std::string::npos) << message;
  EXPECT_NE(message.find("through a symbolic link"), std::string::npos) << message;
}

}  // namespace
}  // namespace tessera
