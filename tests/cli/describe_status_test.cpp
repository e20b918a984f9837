// The one-line job status of `tessera status` and `watch`.
#include <gtest/gtest.h>

#include "node/cli/farm_client.h"

namespace tessera::node {
namespace {

v1::JobStatus status(v1::JobState state, double etaSeconds) {
  v1::JobStatus s;
  s.set_job_id("j-3");
  s.set_name("shot");
  s.set_state(state);
  s.set_tiles_total(480);
  s.set_tiles_done(120);
  s.set_frame_count(12);
  s.set_frames_done(2);
  s.set_eta_seconds(etaSeconds);
  return s;
}

TEST(DescribeStatus, APausedJobShowsNoEtaSinceItsRateBasedEtaOnlyGrows) {
  EXPECT_EQ(describeStatus(status(v1::JOB_RUNNING, 31.4)),
            "j-3 'shot' RUNNING 120/480 tiles, 2/12 frames, ETA 31 s");
  EXPECT_EQ(describeStatus(status(v1::JOB_PAUSED, 31.4)),
            "j-3 'shot' PAUSED 120/480 tiles, 2/12 frames");
  EXPECT_EQ(describeStatus(status(v1::JOB_QUEUED, -1)),
            "j-3 'shot' QUEUED 120/480 tiles, 2/12 frames");
}

}  // namespace
}  // namespace tessera::node
