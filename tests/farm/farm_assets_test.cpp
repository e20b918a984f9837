// Scene assets travel by content hash: found on the master (OBJ, its MTL library, texture maps),
// fetched by each worker once, laid out under the same relative paths.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "farm_fixture.h"
#include "node/common/invalid_job.h"
#include "node/master/scene_assets.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_files.h"

namespace tessera::node {
namespace {

// Records the asset root each render saw, to check the files are there.
class AssetCheckingBackend final : public TileBackend {
 public:
  ImageBuffer render(const std::string& sceneHash, const v1::Scene& scene,
                     const std::filesystem::path& assetRoot, int frame, PixelRect rect,
                     const std::atomic<bool>& cancel, RenderStats& stats) override {
    std::ifstream obj(assetRoot / "mesh/box.obj");
    std::ifstream mtl(assetRoot / "mesh/box.mtl");
    std::ifstream texture(assetRoot / "mesh/maps/wood.png");
    if (obj && mtl && texture) complete++;
    return pattern.render(sceneHash, scene, assetRoot, frame, rect, cancel, stats);
  }
  std::atomic<int> complete{0};
  testing::PatternBackend pattern;
};

void writeAssets(const std::filesystem::path& root) {
  std::filesystem::create_directories(root / "mesh/maps");
  std::ofstream(root / "mesh/box.obj") << "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(root / "mesh/box.mtl")
      << "newmtl wood\nKd 0.5 0.5 0.5\nmap_Kd -bm 1 maps/wood.png\n";
  std::ofstream(root / "mesh/maps/wood.png") << "not really a png, but bytes to ship";
}

v1::JobSpec meshJob() {
  v1::JobSpec spec = testing::smallJob("mesh.exr");
  auto* object = spec.mutable_scene()->add_objects();
  object->set_name("box");
  object->mutable_mesh()->set_path("mesh/box.obj");
  return spec;
}

TEST(FarmAssets, CollectsTheObjItsMaterialLibraryAndTextureMaps) {
  const auto root = testing::scratch("collect");
  writeAssets(root);
  const auto assets = collectSceneAssets(meshJob().scene(), root);
  ASSERT_EQ(assets.size(), 3u);
  EXPECT_EQ(assets[0].path, "mesh/box.obj");
  EXPECT_EQ(assets[1].path, "mesh/box.mtl");
  EXPECT_EQ(assets[2].path, "mesh/maps/wood.png");
  EXPECT_EQ(assets[2].contentHash.size(), 64u);
  std::filesystem::remove(root / "mesh/maps/wood.png");
  try {
    collectSceneAssets(meshJob().scene(), root);
    FAIL() << "a missing texture was not noticed";
  } catch (const InvalidJob& missing) {
    EXPECT_EQ(missing.field,
              "spec.scene.objects[1] ('box').mesh 'mesh/box.obj' material 'wood'.map_kd");
    EXPECT_NE(std::string(missing.what()).find("material 'wood'.map_kd: 'mesh/maps/wood.png'"),
              std::string::npos)
        << missing.what();
  }
  std::filesystem::remove_all(root);
}

void writeExr(const std::filesystem::path& file) {
  ImageBuffer image(4, 2, {"R", "G", "B"});
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = 0.1f * (i % 7);
  writeExrFile(file, image);
}

// The files the farm ships are the files a render reads: a textured OBJ (its MTL library names
// a map the renderer reads and an ambient map it does not), a scene material's image map and an
// environment map, beside a file the scene does not name.
TEST(FarmAssets, ShipsExactlyTheFilesTheRendererReads) {
  const auto root = testing::scratch("agree");
  std::filesystem::create_directories(root / "mesh/maps");
  std::ofstream(root / "mesh/box.obj")
      << "mtllib absent.mtl box.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
         "usemtl wood\nf 1/1 2/2 3/3\n";
  std::ofstream(root / "mesh/box.mtl")
      << "newmtl wood\nKd 0.5 0.5 0.5\nmap_Kd maps/wood.exr\nmap_Ka maps/ambient.exr\n";
  writeExr(root / "mesh/maps/wood.exr");
  writeExr(root / "mesh/maps/ambient.exr");
  writeExr(root / "floor.exr");
  writeExr(root / "sky.exr");
  writeExr(root / "unrelated.exr");
  v1::Scene scene = testing::smallScene();
  auto* mesh = scene.add_objects();
  mesh->set_name("box");
  mesh->mutable_mesh()->set_path("mesh/box.obj");
  auto* floor = scene.add_materials();
  floor->set_name("floor");
  floor->set_map_kd("floor.exr");
  auto* quad = scene.add_objects();
  quad->set_material("floor");
  *quad->mutable_quad()->mutable_edge1() = testing::vec(1, 0, 0);
  *quad->mutable_quad()->mutable_edge2() = testing::vec(0, 0, 1);
  scene.mutable_environment()->set_map("sky.exr");

  std::set<std::string> shipped, listed, read;
  for (const auto& asset : collectSceneAssets(scene, root)) shipped.insert(asset.path);
  for (const auto& file : sceneFiles(scene, root)) listed.insert(file.path);
  const auto build = buildFrame(scene, root, 0);  // held: the loop must not outlive it
  const auto resolvedRoot = std::filesystem::canonical(root);
  for (const auto& file : build->files)
    read.insert(file.lexically_relative(resolvedRoot).generic_string());
  const std::set<std::string> expected = {"mesh/box.obj", "mesh/box.mtl", "mesh/maps/wood.exr",
                                          "floor.exr", "sky.exr"};
  EXPECT_EQ(read, expected);
  EXPECT_EQ(shipped, read);
  EXPECT_EQ(listed, read);
  std::filesystem::remove_all(root);
}

TEST(FarmAssets, EachWorkerFetchesEachBlobOnceAndFindsTheFilesInPlace) {
  testing::FarmHarness farm;
  writeAssets(farm.options.assetRoot);
  farm.startMaster();
  auto backend = std::make_shared<AssetCheckingBackend>();
  farm.startWorkers(2, backend);
  const std::string id = farm.client().submit(meshJob());
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  farm.stopWorkers();
  EXPECT_EQ(backend->complete.load(), 12) << "a render ran without its assets";
  for (const auto& worker : farm.workers) {
    const uint64_t fetched = worker->counters().blobsFetched.load();
    // A worker that rendered anything fetched the scene, the OBJ, the MTL and the map once.
    EXPECT_TRUE(fetched == 0 || fetched == 4) << fetched;
  }
}

}  // namespace
}  // namespace tessera::node
