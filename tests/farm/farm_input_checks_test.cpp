// Submissions that used to be accepted and then looped, overflowed or failed at assembly are
// refused at submit, naming the field; nothing is stored for them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <string>

#include "farm_fixture.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;

void expectRefused(FarmHarness& farm, const v1::JobSpec& spec, const std::string& field) {
  try {
    farm.client().submit(spec);
    ADD_FAILURE() << "accepted a job that should name " << field;
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::INVALID_ARGUMENT) << error.what();
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(FarmInputChecks, TheLargestFrameNumberIsRefusedInsteadOfLoopingForever) {
  FarmHarness farm;
  farm.startMaster();
  v1::JobSpec last = testing::smallJob("last.exr");
  last.set_frame_start(std::numeric_limits<int>::max());
  last.set_frame_end(std::numeric_limits<int>::max());
  expectRefused(farm, last, "spec.frame_start");
  v1::JobSpec first = testing::smallJob("first.exr");
  first.set_frame_start(std::numeric_limits<int>::min());
  first.set_frame_end(std::numeric_limits<int>::min());
  expectRefused(farm, first, "spec.frame_start");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST(FarmInputChecks, BadAdaptiveSamplingIsRefusedNamingTheField) {
  FarmHarness farm;
  farm.startMaster();
  auto adaptive = [](double target, uint32_t cap, uint32_t spp) {
    v1::JobSpec spec = testing::smallJob("a.exr");
    spec.set_samples_per_pixel(spp);
    spec.mutable_adaptive()->set_target_error(target);
    spec.mutable_adaptive()->set_max_samples_per_pixel(cap);
    return spec;
  };
  expectRefused(farm, adaptive(0, 0, 4), "spec.adaptive.target_error");
  expectRefused(farm, adaptive(-0.1, 0, 4), "spec.adaptive.target_error");
  expectRefused(farm, adaptive(std::numeric_limits<double>::quiet_NaN(), 0, 4),
                "spec.adaptive.target_error");
  expectRefused(farm, adaptive(0.01, 2, 4), "spec.adaptive.max_samples_per_pixel");
  expectRefused(farm, adaptive(0.01, 1u << 20, 4), "spec.adaptive.max_samples_per_pixel");
  expectRefused(farm, adaptive(0.01, 0, 1), "spec.samples_per_pixel");
  EXPECT_TRUE(farm.client().list(true).empty());
  // A good one is stored with the default cap filled in: 16 x spp.
  const std::string id = farm.client().submit(adaptive(0.01, 0, 4));
  EXPECT_EQ(farm.master->core().scheduler().job(id).spec.adaptive().max_samples_per_pixel(), 64u);
}

TEST(FarmInputChecks, AnAbsurdShutterIsRefused) {
  FarmHarness farm;
  farm.startMaster();
  v1::JobSpec close = testing::smallJob("c.exr");
  close.set_shutter_close(1e308);
  expectRefused(farm, close, "spec.shutter_close");
  v1::JobSpec open = testing::smallJob("o.exr");
  open.set_shutter_open(-1e308);
  expectRefused(farm, open, "spec.shutter_open");
  v1::JobSpec scene = testing::smallJob("s.exr");
  scene.mutable_scene()->mutable_timeline()->set_shutter_close(1e300);
  expectRefused(farm, scene, "spec.scene.timeline.shutter_close");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST(FarmInputChecks, AFileNameTooLongForTheFileSystemIsRefused) {
  FarmHarness farm;
  farm.startMaster();
  expectRefused(farm, testing::smallJob(std::string(300, 'n') + ".exr"), "spec.output_pattern");
  expectRefused(farm, testing::smallJob(std::string(300, 'd') + "/frame.exr"),
                "spec.output_pattern");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST(FarmInputChecks, AnOutputPathThroughARegularFileIsRefused) {
  FarmHarness farm;
  farm.startMaster();
  std::filesystem::create_directories(farm.options.outputRoot);
  std::ofstream(farm.options.outputRoot / "notes.txt") << "a file, not a directory\n";
  expectRefused(farm, testing::smallJob("notes.txt/frame.exr"), "spec.output_pattern");
  std::filesystem::create_directories(farm.options.outputRoot / "taken.exr");
  expectRefused(farm, testing::smallJob("taken.exr"), "spec.output_pattern");
  EXPECT_TRUE(farm.client().list(true).empty());
}

TEST(FarmInputChecks, AnOverlongJobNameIsRefused) {
  FarmHarness farm;
  farm.startMaster();
  v1::JobSpec named = testing::smallJob("n.exr");
  named.set_name(std::string(farm.options.limits.maxJobNameBytes + 1, 'x'));
  expectRefused(farm, named, "spec.name");
  named.set_name(std::string(farm.options.limits.maxJobNameBytes, 'x'));
  EXPECT_FALSE(farm.client().submit(named).empty());
}

TEST(FarmInputChecks, AFrameListWithAnUnreachableNumberIsRefused) {
  FarmHarness farm;
  farm.startMaster();
  v1::JobSpec listed = testing::smallJob("listed.####.exr");
  listed.clear_frame_start();
  listed.clear_frame_end();
  listed.add_frames(1);
  listed.add_frames(std::numeric_limits<int>::max());
  expectRefused(farm, listed, "spec.frames[1]");
  EXPECT_TRUE(farm.client().list(true).empty());
}

// 450,000 spheres: about 13 MB of scene, three times gRPC's default message limit and well
// under FarmLimits::maxSceneBytes (64 MiB).
TEST(FarmInputChecks, ASceneUnderTheSceneLimitButOverFourMiBIsAccepted) {
  FarmHarness farm;
  farm.startMaster();
  v1::JobSpec spec = testing::smallJob("big.exr");
  v1::Scene& scene = *spec.mutable_scene();
  const v1::Object ball = scene.objects(0);
  for (int i = 0; i < 450000; ++i) {
    v1::Object* object = scene.add_objects();
    *object = ball;
    object->set_name(fmt::format("s{}", i));
    object->mutable_sphere()->set_radius(0.001 + 1e-9 * i);
  }
  ASSERT_GT(scene.ByteSizeLong(), 3u * (4u << 20));
  ASSERT_LT(scene.ByteSizeLong(), farm.options.limits.maxSceneBytes);
  const std::string id = farm.client().submit(spec);
  EXPECT_EQ(farm.client().status(id).tiles_total(), 12u);
  // Just over the limit: refused by the master's own check, naming the field, not by the
  // transport (whose limit leaves room for the rest of the request).
  farm.master.reset();
  farm.options.limits.maxSceneBytes = scene.ByteSizeLong() - 1000;
  farm.startMaster();
  expectRefused(farm, spec, "spec.scene");
}

}  // namespace
}  // namespace tessera::node
