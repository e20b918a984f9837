// The local farm's private state (spool, radiosity blobs, the workers' shared cache) lives in
// one scratch directory under TMPDIR, and nothing of it is left once the run is over: with a
// mesh to ship and several workers sharing the cache, and when the job fails.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>

#include "farm_fixture.h"
#include "node/cli/local_farm.h"
#include "render_reference.h"

namespace tessera::node {
namespace {

// TMPDIR pointed at an empty directory of the test's own for the test's lifetime.
class PrivateTemporaryDirectory {
 public:
  explicit PrivateTemporaryDirectory(std::filesystem::path directory)
      : directory_(std::move(directory)) {
    if (const char* value = std::getenv("TMPDIR")) saved_ = value;
    std::filesystem::create_directories(directory_);
    setenv("TMPDIR", directory_.c_str(), 1);
  }
  ~PrivateTemporaryDirectory() {
    if (saved_)
      setenv("TMPDIR", saved_->c_str(), 1);
    else
      unsetenv("TMPDIR");
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory_))
      names.push_back(entry.path().filename().string());
    return names;
  }

 private:
  std::filesystem::path directory_;
  std::optional<std::string> saved_;
};

// A scene in `directory` whose one object is a mesh file beside it.
std::filesystem::path writeMeshScene(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory / "mesh");
  std::ofstream(directory / "mesh/tri.obj") << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(directory / "scene.txtpb") << "";
  return directory / "scene.txtpb";
}

v1::Scene meshScene() {
  v1::Scene scene = testing::tinyMotionScene();
  scene.clear_objects();
  auto* object = scene.add_objects();
  object->set_name("tri");
  object->set_material("floor");
  object->mutable_mesh()->set_path("mesh/tri.obj");
  return scene;
}

// Frame 0 of the mesh scene under `root`, into root/out/tri.exr.
LocalFarmOptions meshJob(const std::filesystem::path& root) {
  LocalFarmOptions options;
  options.scenePath = writeMeshScene(root / "scene");
  options.scene = meshScene();
  options.output = (root / "out" / "tri.exr").string();
  options.frameStart = options.frameEnd = 0;
  options.quiet = true;
  std::filesystem::create_directories(root / "out");
  return options;
}

TEST(LocalFarmScratch, NothingIsLeftWithAMeshAndWorkersSharingTheCache) {
  const auto root = testing::scratch("run");
  PrivateTemporaryDirectory temporary(root / "tmp");
  LocalFarmOptions options = meshJob(root);
  options.threads = 2;
  options.workers = 2;
  LocalFarmReport report;
  ASSERT_EQ(runLocalFarm(options, &report), 0) << report.error;
  EXPECT_TRUE(std::filesystem::exists(root / "out" / "tri.exr"));
  EXPECT_GT(report.tilesRendered, 1u);
  EXPECT_EQ(temporary.entries(), std::vector<std::string>{});
  std::filesystem::remove_all(root);
}

TEST(LocalFarmScratch, NothingIsLeftWhenTheJobFails) {
  const auto root = testing::scratch("fail");
  PrivateTemporaryDirectory temporary(root / "tmp");
  LocalFarmOptions options = meshJob(root);
  options.threads = 1;
  // Every tile fails: the backend throws.
  class FailingBackend final : public TileBackend {
    ImageBuffer render(const std::string&, const v1::Scene&, const std::filesystem::path&, int,
                       PixelRect, const std::atomic<bool>&, RenderStats&) override {
      throw std::runtime_error("this backend always fails");
    }
  };
  options.backend = std::make_shared<FailingBackend>();
  LocalFarmReport report;
  EXPECT_EQ(runLocalFarm(options, &report), 1);
  EXPECT_NE(report.error.find("always fails"), std::string::npos) << report.error;
  EXPECT_EQ(temporary.entries(), std::vector<std::string>{});
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tessera::node
