// The master reads assets and writes frames only beneath its roots, links resolved: a scene in
// the asset root whose mesh, MTL library or texture is a link out (or sits in a linked folder),
// /proc/self/environ, a FIFO, and an output directory linked out of the output root are refused
// with INVALID_ARGUMENT naming the field, and nothing is read or written outside.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "farm_fixture.h"
#include "node/common/blob_store.h"
#include "node/common/content_hash.h"

namespace tessera::node {
namespace {
namespace fs = std::filesystem;

struct Refusal {
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::string message;
};

Refusal submitRefusal(testing::FarmHarness& farm, const v1::JobSpec& spec) {
  try {
    farm.client().submit(spec);
    return {};
  } catch (const FarmCallError& error) {
    return {error.code, error.what()};
  }
}

v1::JobSpec meshJob(const std::string& meshPath) {
  v1::JobSpec spec = testing::smallJob("mesh.exr");
  auto* object = spec.mutable_scene()->add_objects();
  object->set_name("box");
  object->mutable_mesh()->set_path(meshPath);
  return spec;
}

class FarmConfinement : public ::testing::Test {
 protected:
  void SetUp() override {
    outside = farm.root / "outside";
    fs::create_directories(outside);
    std::ofstream(outside / "secret.mtl") << "newmtl stolen\nKd 0.1 0.2 0.3\n";
    std::ofstream(outside / "secret.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(outside / "secret.png") << "bytes outside the asset root";
    assets = farm.options.assetRoot;
    fs::create_directories(assets / "mesh");
  }

  void expectRefused(const v1::JobSpec& spec, const std::string& field, const std::string& why) {
    const Refusal refusal = submitRefusal(farm, spec);
    EXPECT_EQ(refusal.code, grpc::StatusCode::INVALID_ARGUMENT) << refusal.message;
    EXPECT_NE(refusal.message.find(field), std::string::npos) << refusal.message;
    EXPECT_NE(refusal.message.find(why), std::string::npos) << refusal.message;
  }

  testing::FarmHarness farm;
  fs::path outside, assets;
};

TEST_F(FarmConfinement, AMeshLinkedOutOfTheAssetRootIsRefused) {
  farm.startMaster();
  fs::create_symlink(outside / "secret.obj", assets / "mesh/box.obj");
  expectRefused(meshJob("mesh/box.obj"), "spec.scene.objects[1] ('box').mesh.path",
                "through a symbolic link");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST_F(FarmConfinement, AnMtllibOrTextureLinkedOutOfTheAssetRootIsRefused) {
  farm.startMaster();
  std::ofstream(assets / "mesh/box.obj") << "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  fs::create_symlink(outside / "secret.mtl", assets / "mesh/box.mtl");
  expectRefused(meshJob("mesh/box.obj"), "mtllib box.mtl", "through a symbolic link");

  fs::remove(assets / "mesh/box.mtl");
  std::ofstream(assets / "mesh/box.mtl") << "newmtl wood\nKd 0.5 0.5 0.5\nmap_Kd wood.png\n";
  fs::create_symlink(outside / "secret.png", assets / "mesh/wood.png");
  expectRefused(meshJob("mesh/box.obj"), "material 'wood'.map_kd", "through a symbolic link");

  // A texture named by the scene file itself, inside a folder that is a link out.
  fs::create_directory_symlink(outside, assets / "maps");
  v1::JobSpec textured = testing::smallJob("textured.exr");
  textured.mutable_scene()->mutable_materials(0)->set_map_kd("maps/secret.png");
  expectRefused(textured, "spec.scene.materials[0] ('grey').map_kd", "through a symbolic link");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST_F(FarmConfinement, ProcSelfEnvironAndFifosAreRefused) {
  fs::create_symlink("/proc/self/environ", assets / "environ.obj");
  ASSERT_EQ(::mkfifo((assets / "pipe.obj").c_str(), 0600), 0);
  farm.startMaster();
  expectRefused(meshJob("environ.obj"), "spec.scene.objects[1] ('box').mesh.path",
                "through a symbolic link");
  expectRefused(meshJob("pipe.obj"), "spec.scene.objects[1] ('box').mesh.path", "is a FIFO");
  farm.master.reset();
  // Even a master whose asset root is "/" never reads /proc.
  farm.options.assetRoot = "/";
  farm.startMaster();
  expectRefused(meshJob("proc/self/environ"), "spec.scene.objects[1] ('box').mesh.path", "/proc");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST_F(FarmConfinement, AnOutputDirectoryLinkedOutOfTheOutputRootIsRefused) {
  farm.startMaster();
  fs::create_directory_symlink(outside, farm.options.outputRoot / "linked");
  expectRefused(testing::smallJob("linked/frame.exr"), "spec.output_pattern",
                "through a symbolic link");
  // A link planted after the job was accepted: its frame is never written outside.
  // (Submit made the directory; it is swapped for the link.)
  const std::string id = farm.client().submit(testing::smallJob("late/frame.exr"));
  fs::remove(farm.options.outputRoot / "late");
  fs::create_directory_symlink(outside, farm.options.outputRoot / "late");
  farm.startWorkers(2, std::make_shared<testing::PatternBackend>());
  v1::JobStatus status;
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    status = farm.client().status(id);
  } while (status.state() != v1::JOB_FAILED && status.state() != v1::JOB_DONE &&
           std::chrono::steady_clock::now() < giveUp);
  farm.stopWorkers();
  EXPECT_NE(status.state(), v1::JOB_DONE);
  for (const auto& entry : fs::directory_iterator(outside))
    EXPECT_EQ(entry.path().filename().string().rfind("frame", 0), std::string::npos)
        << entry.path() << " was written outside the output root";
}

TEST(FarmBlobStore, AnAssetSwappedForALinkAfterSubmissionIsNotServed) {
  const fs::path root = testing::scratch("assets");
  const fs::path outside = testing::scratch("outside");
  const std::string bytes = "texture bytes";
  std::ofstream(root / "wood.png") << bytes;
  std::ofstream(outside / "wood.png") << bytes;  // same bytes: the hash check alone passes
  BlobStore blobs;
  blobs.addFile(contentHash(bytes), root, "wood.png");
  ASSERT_EQ(blobs.read(contentHash(bytes)).value_or(""), bytes);
  fs::remove(root / "wood.png");
  fs::create_symlink(outside / "wood.png", root / "wood.png");
  EXPECT_FALSE(blobs.read(contentHash(bytes)).has_value());
  fs::remove_all(root);
  fs::remove_all(outside);
}

}  // namespace
}  // namespace tessera::node
