// Assets in over real gRPC on 127.0.0.1: `tessera submit SCENE` from a directory the master
// knows nothing of hashes the scene's files (the one list, renderer/scene_files.h), uploads only
// those the master lacks, and the job renders from them exactly as from the master's asset root;
// uploads with a wrong hash, over a size limit, and jobs naming files never uploaded or paths
// leaving the scene's directory are refused naming the field or the limit, and store nothing.
#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "farm_fixture.h"
#include "node/common/content_hash.h"
#include "tests/support/run_command.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;

// Counts renders that found the scene's three files laid out where the scene names them.
class FilesInPlaceBackend final : public TileBackend {
 public:
  ImageBuffer render(const std::string& sceneHash, const v1::Scene& scene,
                     const std::filesystem::path& assetRoot, int frame, PixelRect rect,
                     const std::atomic<bool>& cancel, RenderStats& stats) override {
    if (testing::fileBytes(assetRoot / "mesh/maps/wood.png") == kTexture &&
        std::filesystem::exists(assetRoot / "mesh/box.obj") &&
        std::filesystem::exists(assetRoot / "mesh/box.mtl"))
      complete++;
    return pattern.render(sceneHash, scene, assetRoot, frame, rect, cancel, stats);
  }
  static constexpr const char* kTexture = "not really a png, but bytes to ship";
  std::atomic<int> complete{0};
  testing::PatternBackend pattern;
};

// A triangle mesh with a material library; `texture` adds an image map to it.
void writeMesh(const std::filesystem::path& root, bool texture) {
  std::filesystem::create_directories(root / "mesh/maps");
  std::ofstream(root / "mesh/box.obj")
      << "mtllib box.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nusemtl wood\nf 1 2 3\n";
  std::ofstream(root / "mesh/box.mtl") << "newmtl wood\nKd 0.7 0.4 0.2\n"
                                       << (texture ? "map_Kd maps/wood.png\n" : "");
  if (texture) std::ofstream(root / "mesh/maps/wood.png") << FilesInPlaceBackend::kTexture;
}

v1::Scene meshScene() {
  v1::Scene scene = testing::smallScene();
  scene.clear_objects();
  auto* object = scene.add_objects();
  object->set_name("box");
  object->mutable_mesh()->set_path("mesh/box.obj");
  return scene;
}

std::filesystem::path writeScene(const std::filesystem::path& directory) {
  std::string text;
  EXPECT_TRUE(google::protobuf::TextFormat::PrintToString(meshScene(), &text));
  const auto file = directory / "scene.txtpb";
  std::ofstream(file) << text;
  return file;
}

std::string submitCommand(const FarmHarness& farm, const std::filesystem::path& scene,
                          const std::string& output, const std::string& extra = "") {
  return fmt::format("submit {} -o {} --watch --master {} --token {} {}", scene.string(), output,
                     farm.address(), farm.options.clientToken, extra);
}

TEST(FarmAssetUpload, SubmitFromAnyDirectoryUploadsOnlyWhatTheMasterLacks) {
  FarmHarness farm;
  farm.startMaster();
  auto backend = std::make_shared<FilesInPlaceBackend>();
  farm.startWorkers(1, backend);
  const auto here = farm.root / "artist";  // not under the master's asset root
  writeMesh(here, true);
  const auto scene = writeScene(here);
  const auto first = tessera::testing::runTessera(submitCommand(farm, scene, "first.exr"));
  ASSERT_EQ(first.exitCode, 0) << first.output;
  EXPECT_NE(first.output.find("3 scene file(s): 3 uploaded"), std::string::npos) << first.output;
  EXPECT_EQ(backend->complete.load(), 12) << "every tile's render found the files in place";
  auto& store = farm.master->core().assetStore();
  for (const char* file : {"mesh/box.obj", "mesh/box.mtl", "mesh/maps/wood.png"})
    EXPECT_TRUE(store.has(contentHash(testing::fileBytes(here / file)))) << file;

  // Again, with the texture changed: only that file goes up.
  std::ofstream(here / "mesh/maps/wood.png") << "other bytes";
  const auto second = tessera::testing::runTessera(submitCommand(farm, scene, "second.exr"));
  ASSERT_EQ(second.exitCode, 0) << second.output;
  EXPECT_NE(second.output.find("3 scene file(s): 1 uploaded (11 bytes), 2 already on the master"),
            std::string::npos)
      << second.output;
  EXPECT_TRUE(store.has(contentHash("other bytes")));
}

TEST(FarmAssetUpload, AnUploadedSceneRendersByteIdenticalToTheMastersAssetRoot) {
  FarmHarness farm;
  farm.startMaster();
  farm.startWorkers(2, nullptr);  // the real renderer, reading the OBJ and its MTL
  const auto here = farm.root / "artist";
  writeMesh(here, false);
  writeMesh(farm.options.assetRoot / "shot", false);
  const auto scene = writeScene(here);
  const auto uploaded = tessera::testing::runTessera(submitCommand(farm, scene, "uploaded.exr"));
  ASSERT_EQ(uploaded.exitCode, 0) << uploaded.output;
  const auto onMaster =
      tessera::testing::runTessera(submitCommand(farm, scene, "master.exr", "--asset-root shot"));
  ASSERT_EQ(onMaster.exitCode, 0) << onMaster.output;
  EXPECT_EQ(onMaster.output.find("uploaded"), std::string::npos) << onMaster.output;
  const std::string bytes = testing::fileBytes(farm.options.outputRoot / "uploaded.exr");
  ASSERT_FALSE(bytes.empty());
  EXPECT_EQ(bytes, testing::fileBytes(farm.options.outputRoot / "master.exr"));
}

// The gRPC status of a client call and its message.
std::pair<grpc::StatusCode, std::string> outcome(const std::function<void()>& call) {
  try {
    call();
  } catch (const FarmCallError& error) {
    return {error.code, error.what()};
  }
  return {grpc::StatusCode::OK, ""};
}

TEST(FarmAssetUpload, BadUploadsAndJobsAreRefusedNamingTheFieldOrTheLimitAndStoreNothing) {
  FarmHarness farm;
  farm.options.limits.maxAssetBytes = 100;
  farm.options.limits.maxAssetStoreBytes = 150;
  farm.startMaster();
  auto client = farm.client();
  auto& store = farm.master->core().assetStore();
  const auto file = [&](const std::string& name, const std::string& bytes) {
    const auto path = farm.root / name;
    std::ofstream(path) << bytes;
    return path;
  };
  const std::string small(90, 's');
  const auto smallFile = file("small", small);

  auto [code, message] = outcome([&] { client.uploadAsset(contentHash("other"), smallFile, 90); });
  EXPECT_EQ(code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("content_hash: the bytes uploaded hash to " + contentHash(small)),
            std::string::npos)
      << message;
  std::tie(code, message) = outcome([&] { client.uploadAsset(contentHash(small), smallFile, 80); });
  EXPECT_EQ(code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("more bytes than the 80 announced"), std::string::npos) << message;
  const std::string big(120, 'b');
  std::tie(code, message) =
      outcome([&] { client.uploadAsset(contentHash(big), file("big", big), 120); });
  EXPECT_EQ(code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(message.find("total_bytes: 120 is over the master's limit of 100 bytes per asset"),
            std::string::npos)
      << message;
  std::tie(code, message) = outcome([&] { client.findMissingAssets({"not-a-hash"}); });
  EXPECT_EQ(code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("content_hashes[0]: 'not-a-hash' is not a SHA-256"), std::string::npos)
      << message;
  EXPECT_FALSE(store.has(contentHash(small)));
  EXPECT_EQ(store.storedBytes(), 0u);

  // Within the limits it is stored; the next one would overflow the store.
  EXPECT_EQ(client.findMissingAssets({contentHash(small)}).size(), 1u);
  client.uploadAsset(contentHash(small), smallFile, 90);
  EXPECT_TRUE(client.findMissingAssets({contentHash(small)}).empty());
  EXPECT_EQ(store.storedBytes(), 90u);
  const std::string more(80, 'm');
  std::tie(code, message) =
      outcome([&] { client.uploadAsset(contentHash(more), file("more", more), 80); });
  EXPECT_EQ(code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(message.find("over its limit of 150 bytes (90 stored)"), std::string::npos) << message;
  int leftovers = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(farm.options.dataDirectory / "assets"))
    leftovers += entry.path().filename().string().rfind("tmp-", 0) == 0;
  EXPECT_EQ(leftovers, 0) << "a refused upload left a temporary file";

  // Jobs naming uploads wrongly.
  const auto submitWith = [&](const std::string& path, const std::string& hash, uint64_t size) {
    v1::JobSpec spec = testing::smallJob("refused.exr");
    *spec.mutable_scene() = meshScene();
    auto* asset = spec.add_uploaded_assets();
    asset->set_path(path);
    asset->set_content_hash(hash);
    asset->set_size(size);
    return outcome([&] { client.submit(spec); });
  };
  std::tie(code, message) = submitWith("mesh/box.obj", contentHash(more), 80);
  EXPECT_EQ(code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("spec.uploaded_assets[0].content_hash: " + contentHash(more) +
                         " was not uploaded"),
            std::string::npos)
      << message;
  std::tie(code, message) = submitWith("../box.obj", contentHash(small), 90);
  EXPECT_NE(message.find("spec.uploaded_assets[0].path: '../box.obj' must be relative"),
            std::string::npos)
      << message;
  std::tie(code, message) = submitWith("mesh/box.obj", contentHash(small), 91);
  EXPECT_NE(message.find("spec.uploaded_assets[0].size: 91 bytes"), std::string::npos) << message;
  // The one list decides what the scene needs: its mesh was uploaded under another path.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  client.uploadAsset(contentHash(obj), file("obj", obj), obj.size());
  std::tie(code, message) = submitWith("mesh/other.obj", contentHash(obj), obj.size());
  EXPECT_EQ(code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("spec.scene.objects[0] ('box').mesh"), std::string::npos) << message;
  EXPECT_TRUE(client.list(true).empty());
  // Named right, the same job is accepted.
  std::tie(code, message) = submitWith("mesh/box.obj", contentHash(obj), obj.size());
  EXPECT_EQ(code, grpc::StatusCode::OK) << message;
}

}  // namespace
}  // namespace tessera::node
