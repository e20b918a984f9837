#include "scheduler/tile_intake.h"

#include <gtest/gtest.h>

#include <cerrno>

#include "scheduler/manual_clock.h"
#include "test_job.h"
#include "tests/support/oversized_exr.h"
#include "tile_fixture.h"

namespace tessera::scheduler {
namespace {

class TileIntakeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = testing::scratchDirectory("intake");
    spool = std::make_unique<TileSpool>(directory / "spool");
    intake = std::make_unique<TileIntake>(scheduler, *spool);
    jobId = scheduler.submit(testing::smallJob(1, 1, 5));
    grant = *scheduler.lease("w1");
  }
  void TearDown() override { std::filesystem::remove_all(directory); }

  // A refused tile leaves nothing in the spool and its task comes back as a retry.
  void expectRefusedAndRequeued(const std::string& bytes, const std::string& wordInMessage) {
    try {
      intake->accept(grant.lease.id, bytes);
      FAIL() << "tile accepted";
    } catch (const TileRejected& rejected) {
      EXPECT_NE(std::string(rejected.what()).find(wordInMessage), std::string::npos)
          << rejected.what();
    }
    EXPECT_FALSE(std::filesystem::exists(spool->path(jobId, grant.task.id)));
    EXPECT_EQ(scheduler.status(jobId).tiles_done(), 0u);
    const Task task = scheduler.task(grant.task.id);
    EXPECT_EQ(task.state, TaskState::Ready);
    EXPECT_EQ(task.attempts, 1);
    EXPECT_THROW(intake->accept(grant.lease.id, testing::tileBytes(grant.task)), LeaseRefused);
  }

  std::filesystem::path directory;
  ManualClock clock;
  Scheduler scheduler{clock, nullptr};
  std::unique_ptr<TileSpool> spool;
  std::unique_ptr<TileIntake> intake;
  std::string jobId;
  LeaseGrant grant;
};

TEST_F(TileIntakeTest, CorrectTileIsSpooledAndItsTaskDone) {
  const std::string bytes = testing::tileBytes(grant.task);
  intake->accept(grant.lease.id, bytes);
  EXPECT_EQ(spool->read(jobId, grant.task.id), bytes);
  EXPECT_EQ(scheduler.task(grant.task.id).state, TaskState::Done);
  EXPECT_EQ(scheduler.status(jobId).tiles_done(), 1u);
}

TEST_F(TileIntakeTest, SecondUploadUnderTheSameLeaseIsRefused) {
  intake->accept(grant.lease.id, testing::tileBytes(grant.task));
  EXPECT_THROW(intake->accept(grant.lease.id, testing::tileBytes(grant.task)), LeaseRefused);
  EXPECT_EQ(scheduler.status(jobId).tiles_done(), 1u);
}

TEST_F(TileIntakeTest, StaleLeaseIsRefusedAndNothingIsWritten) {
  clock.advanceMs(SchedulerOptions{}.leaseDurationMs + 1);
  EXPECT_THROW(intake->accept(grant.lease.id, testing::tileBytes(grant.task)), LeaseRefused);
  EXPECT_FALSE(std::filesystem::exists(spool->path(jobId, grant.task.id)));
  EXPECT_EQ(scheduler.task(grant.task.id).state, TaskState::Ready);
}

// Writing the tile takes so long that the lease runs out meanwhile (a slow disk, a stop).
class ClockAdvancingOps final : public FileOps {
 public:
  ClockAdvancingOps(ManualClock& clock, int64_t byMs) : clock_(clock), byMs_(byMs) {}
  int fsync(int fd) const override {
    clock_.advanceMs(byMs_);
    return ::fsync(fd);
  }

 private:
  ManualClock& clock_;
  int64_t byMs_;
};

TEST_F(TileIntakeTest, AnUploadRefusedAfterItsWriteLeavesNoSpoolFile) {
  TileSpool slow(directory / "spool",
                 std::make_shared<ClockAdvancingOps>(clock, SchedulerOptions{}.leaseDurationMs));
  TileIntake intake(scheduler, slow);
  EXPECT_THROW(intake.accept(grant.lease.id, testing::tileBytes(grant.task)), LeaseRefused);
  EXPECT_FALSE(std::filesystem::exists(slow.path(jobId, grant.task.id)));
  EXPECT_TRUE(std::filesystem::is_empty(slow.path(jobId, grant.task.id).parent_path()));
  EXPECT_EQ(scheduler.status(jobId).tiles_done(), 0u);
}

TEST_F(TileIntakeTest, AFailedSpoolWriteKeepsTheLeaseSoTheTileCanBeSentAgain) {
  struct NoSpace final : FileOps {
    ssize_t write(int, const void*, size_t) const override {
      errno = ENOSPC;
      return -1;
    }
  };
  TileSpool full(directory / "spool", std::make_shared<NoSpace>());
  TileIntake failing(scheduler, full);
  EXPECT_THROW(failing.accept(grant.lease.id, testing::tileBytes(grant.task)), SpoolWriteError);
  EXPECT_EQ(scheduler.task(grant.task.id).attempts, 0);
  intake->accept(grant.lease.id, testing::tileBytes(grant.task));  // space is back
  EXPECT_EQ(scheduler.status(jobId).tiles_done(), 1u);
}

TEST_F(TileIntakeTest, WrongSizeIsRefused) {
  Task smaller = grant.task;
  smaller.x1 -= 1;
  expectRefusedAndRequeued(testing::tileBytes(smaller),
                           "dataWindow: (0, 0) - (30, 31), expected (0, 0) - (31, 31)");
}

TEST_F(TileIntakeTest, WrongOriginIsRefused) {
  Task moved = grant.task;
  moved.x0 += 32;
  moved.x1 += 32;
  expectRefusedAndRequeued(testing::tileBytes(moved),
                           "dataWindow: (32, 0) - (63, 31), expected (0, 0) - (31, 31)");
}

TEST_F(TileIntakeTest, WrongChannelsAreRefused) {
  const std::string bytes =
      encodeExr(testing::tileImage(grant.task, {"R", "G", "B"}), {grant.task.x0, grant.task.y0})
          .bytes;
  expectRefusedAndRequeued(bytes, "channels: [B, G, R], expected [R, G, B, A]");
}

TEST_F(TileIntakeTest, WrongPixelTypeIsRefused) {
  ExrWriteOptions asFloat;
  asFloat.pixelType = ExrPixelType::Float;
  // The job asks for half with clamping, so a float tile is not what it asked for.
  JobRecord clamped = testing::smallJob();
  clamped.spec.mutable_scene()->mutable_render()->mutable_output()->set_clamp_to_half(true);
  jobId = scheduler.submit(clamped);
  scheduler.cancel("j-1");
  grant = *scheduler.lease("w1");
  const std::string bytes =
      encodeExr(testing::tileImage(grant.task), {grant.task.x0, grant.task.y0}, asFloat).bytes;
  expectRefusedAndRequeued(bytes, "channels: 'A' stores float, expected half");
}

TEST_F(TileIntakeTest, CorruptExrIsRefused) {
  std::string bytes = testing::tileBytes(grant.task);
  bytes[bytes.size() / 2] ^= 0x5a;
  expectRefusedAndRequeued(bytes, "is refused: EXR tile: ");
}

TEST_F(TileIntakeTest, TruncatedExrIsRefused) {
  const std::string bytes = testing::tileBytes(grant.task);
  expectRefusedAndRequeued(bytes.substr(0, bytes.size() - 10), "is refused: EXR tile: ");
}

TEST_F(TileIntakeTest, AHeaderClaimingAHugeImageIsRefusedNamingItsDataWindow) {
  // 43 kB of valid, ZIP-compressed EXR that decodes to 64 MiB of floats: refused on its header.
  expectRefusedAndRequeued(
      tessera::testing::oversizedExr(4096, 4096),
      "EXR tile: dataWindow: (0, 0) - (4095, 4095), expected (0, 0) - (31, 31)");
}

TEST_F(TileIntakeTest, GarbageIsRefused) {
  expectRefusedAndRequeued("definitely not an exr", "is refused: EXR tile: ");
}

}  // namespace
}  // namespace tessera::scheduler
