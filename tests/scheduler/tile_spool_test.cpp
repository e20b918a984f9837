// A tile is in the spool only when its bytes are on disk and read back intact: every failure
// of write, fsync or close (a full disk) is an error, and a damaged file is recognised.
#include "scheduler/tile_spool.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "tile_fixture.h"

namespace tessera::scheduler {
namespace {

// Fails one system call the way a full or broken disk does.
class FailingOps final : public FileOps {
 public:
  enum Call { Write, ShortWrite, Fsync, Close };
  explicit FailingOps(Call call) : call_(call) {}
  ssize_t write(int fd, const void* data, size_t size) const override {
    if (call_ == Write) {
      errno = ENOSPC;
      return -1;
    }
    if (call_ == ShortWrite) return ::write(fd, data, std::max<size_t>(1, size / 2));
    return ::write(fd, data, size);
  }
  int fsync(int fd) const override {
    if (call_ != Fsync) return ::fsync(fd);
    errno = EIO;
    return -1;
  }
  int close(int fd) const override {
    const int result = ::close(fd);
    if (call_ != Close) return result;
    errno = EDQUOT;  // NFS and quotas report late, at close
    return -1;
  }

 private:
  Call call_;
};

std::vector<std::string> filesIn(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(directory, error))
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  return names;
}

std::string smallTile() {
  Task task;
  task.id = 3;
  task.frame = 1;
  task.x1 = 4;
  task.y1 = 4;
  return testing::tileBytes(task);  // a few hundred bytes: smaller than any stream buffer
}

TEST(TileSpool, EveryFailingCallIsAnErrorAndLeavesNoFile) {
  const auto root = testing::scratchDirectory("spool-fail");
  const std::string bytes = smallTile();
  ASSERT_LT(bytes.size(), 1024u);
  for (auto call : {FailingOps::Write, FailingOps::Fsync, FailingOps::Close}) {
    TileSpool spool(root / "spool", std::make_shared<FailingOps>(call));
    EXPECT_THROW(spool.write("j-1", 3, bytes), SpoolWriteError) << "call " << call;
    EXPECT_FALSE(std::filesystem::exists(spool.path("j-1", 3))) << "call " << call;
    EXPECT_TRUE(filesIn(root).empty()) << "call " << call;
  }
  // Short writes are continued, not mistaken for the whole tile.
  TileSpool partial(root / "spool", std::make_shared<FailingOps>(FailingOps::ShortWrite));
  partial.write("j-1", 3, bytes);
  EXPECT_EQ(partial.read("j-1", 3), bytes);
  std::filesystem::remove_all(root);
}

TEST(TileSpool, AFullFileSystemIsAnErrorNotAnEmptyTile) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const auto root = testing::scratchDirectory("spool-full");
  const auto disk = root / "disk";
  std::filesystem::create_directories(disk);
  if (::mount("tessera-test", disk.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  TileSpool spool(disk / "spool");
  {
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  const std::string bytes = smallTile();
  EXPECT_THROW(spool.write("j-1", 3, bytes), SpoolWriteError);
  EXPECT_FALSE(std::filesystem::exists(spool.path("j-1", 3)));
  // Space comes back: the same tile is stored and reads back whole.
  std::filesystem::remove(disk / "filler");
  spool.write("j-1", 3, bytes);
  EXPECT_EQ(spool.read("j-1", 3), bytes);
  ::umount2(disk.c_str(), MNT_DETACH);
  std::filesystem::remove_all(root);
}

TEST(TileSpool, ATruncatedOrAlteredFileIsRecognisedAsUnusable) {
  const auto root = testing::scratchDirectory("spool-damage");
  TileSpool spool(root / "spool");
  const std::string bytes = smallTile();
  spool.write("j-1", 3, bytes);
  const auto file = spool.path("j-1", 3);
  const auto size = std::filesystem::file_size(file);
  auto expectUnusable = [&](const char* what) {
    try {
      spool.read("j-1", 3);
      ADD_FAILURE() << what << " was read as a good tile";
    } catch (const SpoolTileUnusable& unusable) {
      EXPECT_EQ(unusable.taskId, 3u);
    }
  };
  std::filesystem::resize_file(file, size - 1);
  expectUnusable("a truncated file");
  spool.write("j-1", 3, bytes);
  {
    std::fstream edit(file, std::ios::binary | std::ios::in | std::ios::out);
    edit.seekp(static_cast<std::streamoff>(bytes.size() / 2));
    edit.put('\x5a');
  }
  expectUnusable("an altered file");
  std::filesystem::resize_file(file, 0);
  expectUnusable("an empty file");
  std::filesystem::remove(file);
  expectUnusable("a missing file");
  std::filesystem::remove_all(root);
}

TEST(TileSpool, TemporaryFilesOfADeadProcessAreRemoved) {
  const auto root = testing::scratchDirectory("spool-temporaries");
  TileSpool spool(root / "spool");
  spool.write("j-1", 3, smallTile());
  {
    auto staged = spool.stage("j-2", 4, smallTile());  // never published: removed on scope exit
  }
  EXPECT_EQ(filesIn(root / "spool" / "j-2"), std::vector<std::string>{});
  std::ofstream(root / "spool" / "j-1" / "4.exr.999-0.staging") << "half a tile";
  EXPECT_EQ(spool.removeTemporaries(), 1);
  EXPECT_EQ(filesIn(root / "spool"), std::vector<std::string>{"3.exr"});
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tessera::scheduler
