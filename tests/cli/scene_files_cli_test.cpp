// `tessera scene-files`: the files a scene needs as the renderer lists them, each with its role,
// size and content hash, and a bad scene refused naming its file and line or field.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>

#include "node/common/content_hash.h"
#include "tests/support/run_command.h"

namespace tessera {
namespace {
using testing::runTessera;
namespace fs = std::filesystem;
using RoleAndPath = std::pair<std::string, std::string>;

class SceneFilesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tessera_scene_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "mesh" / "maps");
    fs::create_directories(dir_ / "env");
    write("mesh/block.obj",
          "mtllib block.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl painted\n"
          "f 1/1 2/2 3/3\n");
    write("mesh/block.mtl",
          "newmtl painted\nKd 0.6 0.6 0.6\nmap_Kd -clamp on maps/paint.png\nbump maps/bump.png\n");
    write("mesh/maps/paint.png", "paint bytes");
    write("mesh/maps/bump.png", "bump bytes");
    write("env/sky.hdr", "sky bytes");
    write("wood.png", "wood bytes");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // The printed JSON, checked to parse.
  google::protobuf::Struct listing(const std::string& args) {
    auto r = runTessera("scene-files " + args + " --json");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    google::protobuf::Struct parsed;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.output, &parsed).ok()) << r.output;
    return parsed;
  }
  std::set<RoleAndPath> rolesAndPaths(const google::protobuf::Struct& listed) {
    std::set<RoleAndPath> files;
    for (const auto& entry : listed.fields().at("files").list_value().values()) {
      const auto& f = entry.struct_value().fields();
      files.insert({f.at("role").string_value(), f.at("path").string_value()});
      // Size and hash are the file's, as the master's asset store keys it.
      std::ifstream stream(f.at("file").string_value(), std::ios::binary);
      const std::string bytes{std::istreambuf_iterator<char>(stream), {}};
      EXPECT_EQ(f.at("size").number_value(), static_cast<double>(bytes.size()));
      EXPECT_EQ(f.at("content_hash").string_value(), node::contentHash(bytes));
    }
    return files;
  }
  fs::path dir_;
};

const char* kScene = R"(
camera { position { z: -3 } look_at {} fov_degrees: 40 width: 8 height: 8 }
materials { name: "wood" map_kd: "wood.png" }
objects { name: "block" material: "wood" mesh { path: "mesh/block.obj" } }
objects { name: "ball" material: "wood" sphere { radius: 1 } }
environment { map: "env/sky.hdr" }
)";

TEST_F(SceneFilesCli, ATxtpbSceneListsItsObjMtlTexturesAndEnvironment) {
  auto scene = write("shot.txtpb", kScene);
  const auto listed = listing(scene.string());
  EXPECT_EQ(rolesAndPaths(listed), (std::set<RoleAndPath>{{"scene", scene.string()},
                                                          {"obj", "mesh/block.obj"},
                                                          {"mtl", "mesh/block.mtl"},
                                                          {"texture", "mesh/maps/paint.png"},
                                                          {"texture", "mesh/maps/bump.png"},
                                                          {"texture", "wood.png"},
                                                          {"environment", "env/sky.hdr"}}));
  EXPECT_EQ(listed.fields().at("root").string_value(), dir_.string());
  EXPECT_TRUE(listed.fields().at("adaptive").has_null_value());
}

TEST_F(SceneFilesCli, ABareObjListsItselfItsMtlAndItsMapsAndTakesTheRenderFlags) {
  const auto listed =
      listing((dir_ / "mesh" / "block.obj").string() +
              " --res 20x10 --look-from 1,2,3 --fov 30 --spp 3 --frames 1-5x2 --target-error 0.02");
  EXPECT_EQ(rolesAndPaths(listed),
            (std::set<RoleAndPath>{{"scene", (dir_ / "mesh" / "block.obj").string()},
                                   {"obj", "block.obj"},
                                   {"mtl", "block.mtl"},
                                   {"texture", "maps/paint.png"},
                                   {"texture", "maps/bump.png"}}));
  const auto& scene = listed.fields().at("scene").struct_value().fields();
  const auto& camera = scene.at("camera").struct_value().fields();
  EXPECT_EQ(camera.at("width").number_value(), 20);
  EXPECT_EQ(camera.at("height").number_value(), 10);
  EXPECT_EQ(camera.at("fov_degrees").number_value(), 30);
  EXPECT_EQ(camera.at("position").struct_value().fields().at("y").number_value(), 2);
  EXPECT_EQ(scene.at("render").struct_value().fields().at("samples_per_pixel").number_value(), 3);
  const auto& frames = listed.fields().at("frames").list_value().values();
  ASSERT_EQ(frames.size(), 3);
  EXPECT_EQ(frames[2].number_value(), 5);
  EXPECT_EQ(
      listed.fields().at("adaptive").struct_value().fields().at("target_error").number_value(),
      0.02);
}

TEST_F(SceneFilesCli, AMissingTextureIsRefusedNamingTheObjMaterialAndFile) {
  fs::remove(dir_ / "mesh" / "maps" / "bump.png");
  auto scene = write("shot.txtpb", kScene);
  auto r = runTessera("scene-files " + scene.string() + " --json");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("objects[0] ('block').mesh 'mesh/block.obj' material 'painted'.bump: "
                          "'mesh/maps/bump.png' not found"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("\"files\""), std::string::npos);  // nothing listed
}

TEST_F(SceneFilesCli, ABadSceneOrObjLineIsRefusedNamingTheFileAndLine) {
  auto scene = write("broken.txtpb", "camera {\n  width: wide\n}\n");
  auto r = runTessera("scene-files " + scene.string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find(scene.string() + ": line 2, column 10"), std::string::npos) << r.output;
  write("mesh/block.obj", "mtllib block.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  r = runTessera("scene-files " + (dir_ / "mesh" / "block.obj").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("block.obj: cannot read OBJ"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 5"), std::string::npos) << r.output;
}

TEST_F(SceneFilesCli, AWrongRootAndABadFlagAreRefused) {
  auto scene = write("shot.txtpb", kScene);
  auto r = runTessera("scene-files " + scene.string() + " --root " + (dir_ / "mesh").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("objects[0] ('block').mesh.path: 'mesh/block.obj' not found"),
            std::string::npos)
      << r.output;
  r = runTessera("scene-files " + scene.string() + " --look-at 1,2");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--look-at: expected X,Y,Z (got '1,2')"), std::string::npos) << r.output;
  r = runTessera("scene-files " + scene.string() + " --target-error 0");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--target-error: 0 must be a finite number > 0"), std::string::npos)
      << r.output;
  r = runTessera("scene-files " + scene.string() + " --frames 3-1");
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("--frames: frame spec part '3-1'"), std::string::npos) << r.output;
}

TEST_F(SceneFilesCli, ASceneOnStdinIsReadBeneathTheRootGiven) {
  auto r = runTessera("scene-files - --root " + dir_.string() + " --json < " +
                      write("shot.txtpb", kScene).string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  google::protobuf::Struct parsed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.output, &parsed).ok()) << r.output;
  // No scene file: only the assets.
  EXPECT_EQ(rolesAndPaths(parsed).size(), 6u);
  EXPECT_EQ(rolesAndPaths(parsed).count({"scene", "-"}), 0u);
}

TEST_F(SceneFilesCli, FramesAloneReadTheSpecAsSubmitDoes) {
  auto r = runTessera("scene-files --frames 1-10,20-30x2 --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output, "{\"frames\":[1,2,3,4,5,6,7,8,9,10,20,22,24,26,28,30]}\n");
  r = runTessera("scene-files --frames=-3--1");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output, "-3,-2,-1\n");
  r = runTessera("scene-files --frames 1-x --json");
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("--frames: frame spec part '1-x': expected the last frame"),
            std::string::npos)
      << r.output;
  // The render flags and --root need a scene; neither a scene nor --frames is named.
  r = runTessera("scene-files --frames 1 --spp 4 --json");
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("--spp: needs a scene"), std::string::npos) << r.output;
  r = runTessera("scene-files --json");
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("scene (or --frames SPEC alone, to read a frame spec) is required"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace tessera
