// MasterOptions::throwawayState (the local farm's master): the same frames as a durable master,
// no database or secret files in the data directory, and nothing remembered after a restart.
#include <gtest/gtest.h>

#include <optional>

#include "farm_fixture.h"

namespace tessera::node::testing {
namespace {

struct MasterRun {
  std::string frame;  // the assembled EXR's bytes
  bool jobsDb = false, radiosityDb = false, sessionSecret = false;
  std::optional<grpc::StatusCode> afterRestart;  // status() of the job on a restarted master
};

MasterRun render(bool throwaway) {
  FarmHarness farm(throwaway ? "throwaway" : "durable");
  farm.options.throwawayState = throwaway;
  farm.startMaster();
  farm.startWorkers(2, std::make_shared<PatternBackend>());
  const std::string id = farm.client().submit(smallJob("shot.#.exr"));
  const v1::JobStatus done = farm.waitForJob(id);
  EXPECT_EQ(done.state(), v1::JOB_DONE) << done.error();
  MasterRun run;
  run.frame = fileBytes(farm.options.outputRoot / "shot.1.exr");
  run.jobsDb = std::filesystem::exists(farm.options.dataDirectory / "jobs.db");
  run.radiosityDb = std::filesystem::exists(farm.options.dataDirectory / "radiosity.db");
  run.sessionSecret = std::filesystem::exists(farm.options.dataDirectory / "worker-session.key");
  farm.stopWorkers();
  farm.master.reset();
  farm.startMaster();
  try {
    farm.client().status(id);
  } catch (const FarmCallError& error) {
    run.afterRestart = error.code;
  }
  return run;
}

TEST(ThrowawayState, SameFrameNoStateFilesAndNothingRemembered) {
  const MasterRun durable = render(false);
  const MasterRun throwaway = render(true);
  ASSERT_FALSE(durable.frame.empty());
  EXPECT_EQ(throwaway.frame, durable.frame);
  EXPECT_TRUE(durable.jobsDb);
  EXPECT_TRUE(durable.radiosityDb);
  EXPECT_TRUE(durable.sessionSecret);
  EXPECT_FALSE(durable.afterRestart.has_value());
  EXPECT_FALSE(throwaway.jobsDb);
  EXPECT_FALSE(throwaway.radiosityDb);
  EXPECT_FALSE(throwaway.sessionSecret);
  ASSERT_TRUE(throwaway.afterRestart.has_value());
  EXPECT_EQ(*throwaway.afterRestart, grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace tessera::node::testing
