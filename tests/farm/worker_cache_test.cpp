// The worker's asset cache holds other people's scenes: it is private to its user, a blob found
// on disk is checked against its hash before it is used, and workers sharing the directory do
// not trip over each other's temporary files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

#include "farm_fixture.h"
#include "node/common/content_hash.h"
#include "node/worker/asset_cache.h"

namespace tessera::node {
namespace {

mode_t modeOf(const std::filesystem::path& path) {
  struct stat info {};
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << path;
  return info.st_mode & 07777;
}

TEST(WorkerCache, TheCacheDirectoryIsPrivateEvenWhenItAlreadyExisted) {
  const auto root = testing::scratch("cache");
  const auto fresh = root / "fresh";
  AssetCache created(fresh,
                     [](const std::string&) -> std::string { throw std::runtime_error(""); });
  EXPECT_EQ(modeOf(fresh), 0700u);
  const auto open = root / "open";
  std::filesystem::create_directories(open);
  ::chmod(open.c_str(), 0755);
  AssetCache reused(open, [](const std::string&) -> std::string { throw std::runtime_error(""); });
  EXPECT_EQ(modeOf(open), 0700u);
  std::filesystem::remove_all(root);
}

TEST(WorkerCache, ABlobDamagedOnDiskIsFetchedAgainNotTrusted) {
  const auto root = testing::scratch("cache");
  const std::string good = testing::smallScene(64, 32).SerializeAsString();
  const std::string hash = contentHash(good);
  std::atomic<int> fetched{0};
  auto fetch = [&](const std::string& wanted) {
    EXPECT_EQ(wanted, hash);
    fetched++;
    return good;
  };
  {
    AssetCache first(root, fetch);
    EXPECT_EQ(first.scene(hash)->camera().width(), 64u);
  }
  ASSERT_EQ(fetched.load(), 1);
  // Another valid scene under the same name: parsing alone would not notice.
  std::ofstream(root / "blobs" / hash, std::ios::binary | std::ios::trunc)
      << testing::smallScene(16, 16).SerializeAsString();
  AssetCache second(root, fetch);
  EXPECT_EQ(second.scene(hash)->camera().width(), 64u);
  EXPECT_EQ(fetched.load(), 2);
  EXPECT_EQ(second.rejected(), 1u);
  EXPECT_EQ(testing::fileBytes(root / "blobs" / hash), good);
  // A good blob on disk is used without fetching it again.
  AssetCache third(root, fetch);
  EXPECT_EQ(third.scene(hash)->camera().width(), 64u);
  EXPECT_EQ(fetched.load(), 2);
  std::filesystem::remove_all(root);
}

TEST(WorkerCache, ADamagedFileInAJobsAssetTreeIsReplaced) {
  const auto root = testing::scratch("cache");
  const std::string texture(5000, 't'), scene = testing::smallScene().SerializeAsString();
  auto fetch = [&](const std::string& wanted) {
    return wanted == contentHash(texture) ? texture : scene;
  };
  v1::TaskAssignment task;
  task.set_scene_hash(contentHash(scene));
  auto* asset = task.add_assets();
  asset->set_path("maps/wood.png");
  asset->set_content_hash(contentHash(texture));
  asset->set_size(texture.size());
  std::filesystem::path tree;
  {
    AssetCache first(root, fetch);
    tree = first.assetRoot(task);
  }
  // The file in the tree is a copy (another file system) that was damaged since.
  std::filesystem::remove(tree / "maps/wood.png");
  std::ofstream(tree / "maps/wood.png", std::ios::binary) << "damaged";
  AssetCache second(root, fetch);
  EXPECT_EQ(testing::fileBytes(second.assetRoot(task) / "maps/wood.png"), texture);
  std::filesystem::remove_all(root);
}

TEST(WorkerCache, WorkersSharingTheCacheFetchTheSameBlobAtOnceWithoutFailing) {
  const auto root = testing::scratch("cache");
  const std::string bytes = testing::smallScene().SerializeAsString();
  const std::string hash = contentHash(bytes);
  for (int round = 0; round < 20; ++round) {
    std::filesystem::remove_all(root / "blobs");
    std::atomic<int> arrived{0}, failures{0};
    std::vector<std::thread> workers;
    for (int w = 0; w < 4; ++w)
      workers.emplace_back([&] {
        // Every worker's fetch returns at about the same moment, so their writes overlap.
        AssetCache cache(root, [&](const std::string&) {
          arrived++;
          const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(2);
          while (arrived < 4 && std::chrono::steady_clock::now() < giveUp)
            std::this_thread::yield();
          return bytes;
        });
        try {
          if (cache.scene(hash)->camera().width() != 100u) failures++;
        } catch (const std::exception& error) {
          ADD_FAILURE() << error.what();
          failures++;
        }
      });
    for (auto& worker : workers) worker.join();
    ASSERT_EQ(failures.load(), 0) << "round " << round;
    EXPECT_EQ(testing::fileBytes(root / "blobs" / hash), bytes);
    for (const auto& entry : std::filesystem::directory_iterator(root / "blobs"))
      EXPECT_EQ(entry.path().filename(), hash) << "a temporary file was left behind";
  }
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tessera::node
