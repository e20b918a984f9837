// Radiosity solves as farm tasks, driven through the master's core with a manual clock and the
// real worker-side shooter (no sockets): the solution's bytes do not depend on the split of
// rounds into shooter tasks, the order results arrive in, a lease that expires with its result
// arriving late, or a master restart in the middle of the solve; and they equal an in-process
// solve of the same frame.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <set>

#include "node/common/radiosity_problem.h"
#include "node/master/master_core.h"
#include "node/worker/radiosity_shooter.h"
#include "renderer/radiosity/prepared_solve.h"
#include "renderer/radiosity/progress_serialization.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/solution_serialization.h"
#include "renderer/scene_loader.h"
#include "scheduler/manual_clock.h"
#include "scheduler/radiosity_task.h"

namespace tessera::node {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(TESSERA_SOURCE_DIR) / "scenes";

v1::Scene cubeScene() {
  v1::Scene scene = loadSceneFile(kScenes / "radiosity-cube.txtpb");
  scene.mutable_camera()->set_width(16);
  scene.mutable_camera()->set_height(16);
  scene.mutable_render()->set_samples_per_pixel(1);
  scene.mutable_render()->set_tile_size(8);
  auto* r = scene.mutable_render()->mutable_radiosity();
  r->set_patch_size(0.25);
  r->set_hemicube_resolution(32);
  r->set_shooters_per_round(8);
  r->set_shooting_threshold(0.02);
  return scene;
}

fs::path scratch(const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  auto directory = fs::temp_directory_path() / fmt::format("tessera-rf-{}-{}-{}", getpid(),
                                                           test ? test->name() : "suite", name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory;
}

// A master core and any number of pretend workers that shoot with the real shooter.
class Farm {
 public:
  explicit Farm(fs::path root) : root_(std::move(root)) { start(); }
  ~Farm() {
    core_.reset();
    fs::remove_all(root_);
  }

  void start() {
    MasterOptions options;
    options.dataDirectory = root_ / "data";
    options.outputRoot = root_ / "out";
    options.assetRoot = kScenes;
    options.clientToken = "c";
    options.workerToken = "w";
    options.scheduling.leaseDurationMs = 1000;
    options.scheduling.backoffBaseMs = 1;
    core_ = std::make_unique<MasterCore>(options, clock_);
  }
  void restart() {
    core_.reset();
    start();
  }

  std::string submit(const v1::Scene& scene, uint32_t roundTasks, int lastFrame = 0,
                     const std::string& snapshots = "", const std::string& output = "cube") {
    v1::JobSpec spec;
    spec.set_radiosity_snapshots(snapshots);
    spec.set_name("radiosity");
    *spec.mutable_scene() = scene;
    spec.set_frame_start(0);
    spec.set_frame_end(lastFrame);
    spec.set_output_pattern(output + (lastFrame > 0 ? ".#.exr" : ".exr"));
    spec.set_radiosity_round_tasks(roundTasks);
    return core_->submit(spec);
  }

  // A job of `scene` whose spec `edit` changes first.
  std::string submitSpec(const v1::Scene& scene, const std::function<void(v1::JobSpec&)>& edit) {
    v1::JobSpec spec;
    spec.set_name("radiosity");
    *spec.mutable_scene() = scene;
    spec.set_output_pattern("cube.exr");
    edit(spec);
    return core_->submit(spec);
  }

  std::optional<scheduler::LeaseGrant> lease(const std::string& worker) {
    return core_->scheduler().lease(worker);
  }

  // What the worker uploads for a setup or shooter task.
  std::string shoot(const scheduler::LeaseGrant& grant) {
    const v1::TaskAssignment a = core_->assignment(grant);
    v1::Scene scene;
    EXPECT_TRUE(scene.ParseFromString(*core_->blobs().read(a.scene_hash())));
    if (a.radiosity_setup()) {
      v1::RadiositySetupResult result;
      result.set_prepared_solve(prepareFarmSolve(scene, kScenes, a.frame()));
      // The pretend worker shoots a head start of a set number of rounds (its clock is the
      // test's), when the master offers one and the test asks for it.
      if (a.radiosity_head_start_ms() > 0 && headStartRounds_ > 0) {
        int shot = 0;
        const std::string& bytes = result.prepared_solve();
        result.set_head_start(shooter_.headStart(
            a.scene_hash(), scene, kScenes, a.frame(),
            radiosity::deserializePreparedSolve(std::vector<uint8_t>(bytes.begin(), bytes.end())),
            [&] { return ++shot < headStartRounds_; }));
      }
      return result.SerializeAsString();
    }
    EXPECT_TRUE(a.has_radiosity());
    const auto input = core_->blobs().read(a.radiosity().round_input_hash());
    EXPECT_TRUE(input.has_value());
    return shooter_.shoot(a.scene_hash(), scene, kScenes, a.frame(), a.radiosity(), *input);
  }

  void deliver(const scheduler::LeaseGrant& grant, const std::string& bytes) {
    core_->acceptRadiosity(grant.task, grant.lease.id, bytes);
  }

  void merge() {
    while (core_->advanceRadiosity()) {
    }
  }

  // Runs the solve's setup task, so that round 0 is leasable.
  void prepare() {
    auto grant = lease("w0");
    ASSERT_TRUE(grant);
    ASSERT_TRUE(scheduler::radiosityInfo(grant->task).setup());
    deliver(*grant, shoot(*grant));
    merge();
  }

  // Runs shooter tasks (each leased, shot and delivered in the order `order` puts them) until
  // the first tile is leasable; returns that tile's solution bytes.
  using Order = std::function<void(std::vector<scheduler::LeaseGrant>&)>;
  std::string solve(const Order& order = {}, int stopAfterRounds = -1) {
    int rounds = 0;
    for (int guard = 0; guard < 10000; ++guard) {
      std::vector<scheduler::LeaseGrant> grants;
      while (auto grant = lease(fmt::format("w{}", grants.size() % 3))) {
        if (grant->task.kind != scheduler::TaskKind::Radiosity) {
          const v1::TaskAssignment a = core_->assignment(*grant);
          EXPECT_FALSE(a.radiosity_solution_hash().empty());
          return *core_->blobs().read(a.radiosity_solution_hash());
        }
        grants.push_back(*grant);
      }
      if (grants.empty()) {
        ADD_FAILURE() << "nothing to lease and no tile ready";
        return {};
      }
      if (order) order(grants);
      const bool shooting = scheduler::radiosityInfo(grants.front().task).shooter();
      for (const auto& grant : grants) deliver(grant, shoot(grant));
      merge();
      if (shooting && ++rounds == stopAfterRounds) return {};
    }
    ADD_FAILURE() << "the solve did not end";
    return {};
  }

  MasterCore& core() { return *core_; }
  const fs::path& root() const { return root_; }
  scheduler::ManualClock& clock() { return clock_; }
  // Rounds the worker preparing a solve shoots itself when the master offers a head start
  // (0: it shoots none and the farm shoots every round).
  void setHeadStartRounds(int rounds) { headStartRounds_ = rounds; }

 private:
  int headStartRounds_ = 0;
  fs::path root_;
  scheduler::ManualClock clock_;
  std::unique_ptr<MasterCore> core_;
  RadiosityShooter shooter_{1};
};

// The cube with a small grey panel hung from keyframes: still over frames 0 and 1 (at 24 fps),
// lower from frame 2 on.
v1::Scene cubeWithPanelMovingAtFrameTwo() {
  v1::Scene scene = cubeScene();
  auto* panel = scene.add_objects();
  panel->set_name("panel");
  panel->set_material("wall");
  auto* quad = panel->mutable_quad();
  quad->mutable_corner()->set_x(0.3);
  quad->mutable_corner()->set_y(0.6);
  quad->mutable_corner()->set_z(0.3);
  quad->mutable_edge1()->set_z(0.4);
  quad->mutable_edge2()->set_x(0.4);
  for (const auto& [time, drop] : {std::pair{0.0, 0.0}, {1.0 / 24, 0.0}, {2.0 / 24, -0.2}}) {
    auto* key = panel->mutable_animation()->add_keyframes();
    key->set_time(time);
    key->mutable_transform()->mutable_translate()->set_y(drop);
  }
  return scene;
}

radiosity::RadiositySolution parse(const std::string& bytes) {
  return radiosity::deserializeSolution(std::vector<uint8_t>(bytes.begin(), bytes.end()));
}

class RadiosityRounds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Farm farm(scratch("reference"));
    farm.submit(cubeScene(), 1);
    reference_ = new std::string(farm.solve());
  }
  static void TearDownTestSuite() { delete reference_; }
  static const std::string& reference() { return *reference_; }
  static std::string* reference_;
};
std::string* RadiosityRounds::reference_ = nullptr;

TEST_F(RadiosityRounds, FarmSolveEqualsTheInProcessSolve) {
  const radiosity::RadiositySolution farm = parse(reference());
  ASSERT_GT(farm.report.rounds, 2) << "the test needs several rounds";
  EXPECT_TRUE(farm.report.converged) << farm.report.message;
  const auto problem = farmRadiosityProblem(cubeScene(), kScenes, 0, false);
  ASSERT_TRUE(problem);
  const radiosity::RadiositySolution local = radiosity::solveRadiosity(
      problem->input.surfaces, problem->input.pointLights, problem->settings);
  ASSERT_EQ(local.patchCount(), farm.patchCount());
  EXPECT_EQ(local.report.shots, farm.report.shots);
  EXPECT_EQ(local.report.rounds, farm.report.rounds);
  EXPECT_EQ(local.report.converged, farm.report.converged);
  const size_t n = local.patchCount() * sizeof(Imath::C3f);
  EXPECT_EQ(0, std::memcmp(local.patchRadiosity.data(), farm.patchRadiosity.data(), n));
  EXPECT_EQ(0, std::memcmp(local.patchDirect.data(), farm.patchDirect.data(), n));
  EXPECT_EQ(local.vertexRadiosity, farm.vertexRadiosity);
  EXPECT_EQ(local.vertexIndirect, farm.vertexIndirect);
}

TEST_F(RadiosityRounds, SplitAndArrivalOrderDoNotChangeABit) {
  for (uint32_t parts : {2u, 3u, 8u}) {
    Farm farm(scratch(fmt::format("split{}", parts)));
    farm.submit(cubeScene(), parts);
    const std::string solution = farm.solve([](std::vector<scheduler::LeaseGrant>& grants) {
      std::reverse(grants.begin(), grants.end());  // the last part arrives first
    });
    EXPECT_EQ(solution, reference()) << parts << " shooter tasks per round";
  }
}

TEST_F(RadiosityRounds, ActiveWorkerCountSplitsRoundsAndChangesNothing) {
  Farm farm(scratch("auto"));
  for (const char* worker : {"w0", "w1", "w2"}) farm.lease(worker);  // three workers seen
  farm.submit(cubeScene(), 0);
  // Every round, the first included, is split among the three.
  EXPECT_EQ(farm.solve(), reference());
  const auto tasks = farm.core().scheduler().tasksOfKind("j-1", scheduler::TaskKind::Radiosity);
  int maxParts = 0;
  for (const auto& task : tasks)
    maxParts = std::max(maxParts, scheduler::radiosityInfo(task).parts);
  EXPECT_EQ(maxParts, 3);
}

TEST_F(RadiosityRounds, AHeadStartThenFarmRoundsGiveTheSameBits) {
  for (int rounds : {1, 2}) {
    Farm farm(scratch(fmt::format("headstart{}", rounds)));
    farm.setHeadStartRounds(rounds);
    farm.submit(cubeScene(), 0);  // no split asked for: the master offers a head start
    farm.prepare();
    // The farm carries on from the rounds the preparing worker shot.
    ASSERT_EQ(farm.core().status("j-1").radiosity_size(), 1);
    EXPECT_EQ(farm.core().status("j-1").radiosity(0).rounds(), rounds);
    EXPECT_EQ(farm.solve(), reference()) << rounds << " rounds of head start";
    int firstRound = 1 << 30;
    for (const auto& task :
         farm.core().scheduler().tasksOfKind("j-1", scheduler::TaskKind::Radiosity))
      if (scheduler::radiosityInfo(task).shooter())
        firstRound =
            std::min<int>(firstRound, static_cast<int>(scheduler::radiosityInfo(task).round));
    EXPECT_EQ(firstRound, rounds) << "the farm shot the head start's rounds again";
  }
}

TEST_F(RadiosityRounds, AHeadStartThatEndsTheSolveLeavesNoRoundToTheFarm) {
  Farm farm(scratch("headstartall"));
  farm.setHeadStartRounds(1 << 20);
  farm.submit(cubeScene(), 0);
  farm.prepare();
  EXPECT_EQ(farm.solve(), reference());
  for (const auto& task :
       farm.core().scheduler().tasksOfKind("j-1", scheduler::TaskKind::Radiosity))
    EXPECT_FALSE(scheduler::radiosityInfo(task).shooter()) << task.id;
}

TEST_F(RadiosityRounds, TheMasterOffersAHeadStartByWorkersAndSpec) {
  // The head start a setup task offers, for a job whose spec `edit` sets, with `workers` seen.
  auto offered = [](const std::string& name, int workers,
                    const std::function<void(v1::JobSpec&)>& edit) -> int64_t {
    Farm farm(scratch(name));
    for (int w = 0; w < workers; ++w) farm.lease(fmt::format("seen{}", w));
    farm.submitSpec(cubeScene(), edit);
    auto grant = farm.lease("w0");
    if (!grant || !scheduler::radiosityInfo(grant->task).setup()) return -1;
    return farm.core().assignment(*grant).radiosity_head_start_ms();
  };
  auto none = [](v1::JobSpec&) {};
  EXPECT_EQ(offered("one", 0, none), 10000);  // w0 alone: sharing rounds out gains nothing
  EXPECT_EQ(offered("three", 2, none), 300);
  EXPECT_EQ(offered("split", 0, [](v1::JobSpec& s) { s.set_radiosity_round_tasks(2); }), 0);
  EXPECT_EQ(offered("snaps", 0, [](v1::JobSpec& s) { s.set_radiosity_snapshots("snaps"); }), 0);
  EXPECT_EQ(offered("set", 2, [](v1::JobSpec& s) { s.set_radiosity_head_start_ms(1234); }), 1234);
  EXPECT_EQ(offered("off", 0, [](v1::JobSpec& s) { s.set_radiosity_head_start_ms(0); }), 0);
  EXPECT_EQ(
      offered("capped", 0, [](v1::JobSpec& s) { s.set_radiosity_head_start_ms(4000000000u); }),
      600000);
}

TEST_F(RadiosityRounds, ABadSetupResultIsRefusedAndTheSetupRetried) {
  Farm farm(scratch("badsetup"));
  farm.submit(cubeScene(), 0);
  v1::Scene scene;
  {
    auto grant = farm.lease("w0");
    ASSERT_TRUE(grant);
    ASSERT_TRUE(scene.ParseFromString(
        *farm.core().blobs().read(farm.core().assignment(*grant).scene_hash())));
    // Raw PreparedSolve bytes, as an older worker sent them, are not a RadiositySetupResult.
    EXPECT_THROW(farm.deliver(*grant, prepareFarmSolve(scene, kScenes, 0)),
                 RadiosityResultRejected);
  }
  {
    farm.clock().advanceMs(1000);
    auto grant = farm.lease("w0");
    ASSERT_TRUE(grant);
    ASSERT_TRUE(scheduler::radiosityInfo(grant->task).setup());
    v1::RadiositySetupResult result;
    result.set_prepared_solve(prepareFarmSolve(scene, kScenes, 0));
    result.set_head_start("not a progress");
    EXPECT_THROW(farm.deliver(*grant, result.SerializeAsString()), RadiosityResultRejected);
  }
  // The setup task is retried and an honest result then solves as before.
  farm.clock().advanceMs(1000);
  farm.prepare();
  EXPECT_EQ(farm.solve(), reference());
}

TEST_F(RadiosityRounds, AHeadStartThatIsNotThisSolvesProgressIsRefused) {
  // An honest head start of two rounds, then copies with one field changed each.
  v1::Scene scene = cubeScene();
  const auto problem = farmRadiosityProblem(scene, kScenes, 0, true);
  ASSERT_TRUE(problem);
  RadiosityShooter shooter(1);
  int shot = 0;
  const std::string preparedBytes = prepareFarmSolve(scene, kScenes, 0);
  const std::string honest =
      shooter.headStart("cube", scene, kScenes, 0,
                        radiosity::deserializePreparedSolve(
                            std::vector<uint8_t>(preparedBytes.begin(), preparedBytes.end())),
                        [&] { return ++shot < 2; });
  const auto progress =
      radiosity::deserializeProgress(std::vector<uint8_t>(honest.begin(), honest.end()),
                                     problem->key, problem->mesh->patches.size());
  ASSERT_EQ(progress.rounds, 2);
  using Edit = std::function<void(radiosity::ProgressiveProgress&)>;
  const std::vector<std::pair<std::string, Edit>> edits = {
      {"rounds -2 (a setup task's number)", [](auto& p) { p.rounds = -2; }},
      {"rounds -1 (a gate's number)", [](auto& p) { p.rounds = -1; }},
      {"more rounds than shots", [](auto& p) { p.rounds = p.shots + 1; }},
      {"rounds past int", [](auto& p) { p.rounds = p.shots = int64_t{1} << 40; }},
      {"another emitted power", [](auto& p) { p.emitted *= 0.5; }},
      {"an unshot power its state does not hold", [](auto& p) { p.unshot = 0.0; }},
  };
  for (const auto& [what, edit] : edits) {
    Farm farm(scratch("hostile"));
    farm.submit(scene, 0);
    auto grant = farm.lease("w0");
    ASSERT_TRUE(grant);
    ASSERT_TRUE(scheduler::radiosityInfo(grant->task).setup());
    radiosity::ProgressiveProgress changed = progress;
    edit(changed);
    const auto bytes = radiosity::serializeProgress(problem->key, changed);
    v1::RadiositySetupResult result;
    result.set_prepared_solve(prepareFarmSolve(scene, kScenes, 0));
    result.set_head_start(std::string(bytes.begin(), bytes.end()));
    EXPECT_THROW(farm.deliver(*grant, result.SerializeAsString()), RadiosityResultRejected) << what;
  }
}

TEST_F(RadiosityRounds, ExpiredLeaseIsRedoneAndItsLateResultRefused) {
  Farm farm(scratch("expired"));
  farm.submit(cubeScene(), 2);
  farm.solve({}, 1);
  // Round 1: worker "slow" leases a slice and goes quiet past its lease.
  auto slow = farm.lease("slow");
  ASSERT_TRUE(slow && slow->task.kind == scheduler::TaskKind::Radiosity);
  const std::string late = farm.shoot(*slow);
  farm.clock().advanceMs(1500);
  farm.core().scheduler().expireLeases();
  // Another worker does the same slice again (and the other slice); the slow one's result
  // then arrives and is refused without touching the round.
  std::vector<scheduler::LeaseGrant> redo;
  while (auto grant = farm.lease("fast")) redo.push_back(*grant);
  ASSERT_EQ(redo.size(), 2u);
  for (const auto& grant : redo) farm.deliver(grant, farm.shoot(grant));
  EXPECT_THROW(farm.deliver(*slow, late), scheduler::LeaseRefused);
  farm.merge();
  EXPECT_EQ(farm.solve(), reference());
}

TEST_F(RadiosityRounds, RestartedMasterResumesAtTheLastMergedRound) {
  Farm farm(scratch("restart"));
  farm.submit(cubeScene(), 3);
  farm.solve({}, 2);
  // A slice of round 2 is delivered, then the master goes down before the round is complete.
  auto first = farm.lease("w");
  ASSERT_TRUE(first);
  farm.deliver(*first, farm.shoot(*first));
  const auto before = farm.core().status("j-1");
  ASSERT_EQ(before.radiosity_size(), 1);
  EXPECT_EQ(before.radiosity(0).rounds(), 2);
  farm.restart();
  const auto after = farm.core().status("j-1");
  ASSERT_EQ(after.radiosity_size(), 1);
  EXPECT_EQ(after.radiosity(0).rounds(), 2) << "merged rounds were lost or redone";
  EXPECT_FALSE(after.radiosity(0).done());
  EXPECT_EQ(farm.solve(), reference());
}

TEST_F(RadiosityRounds, StatusShowsRoundUnshotFractionAndAnEstimate) {
  Farm farm(scratch("status"));
  farm.submit(cubeScene(), 2);
  farm.solve({}, 3);
  const auto status = farm.core().status("j-1");
  ASSERT_EQ(status.radiosity_size(), 1);
  const auto& line = status.radiosity(0);
  EXPECT_EQ(line.rounds(), 3);
  EXPECT_EQ(line.shots(), 24);
  EXPECT_GT(line.unshot_fraction(), line.threshold());
  EXPECT_LT(line.unshot_fraction(), 1.0);
  EXPECT_GT(line.rounds_left_estimate(), 0.0);
  EXPECT_FALSE(line.done());
  EXPECT_EQ(status.tiles_done(), 0u);
}

TEST_F(RadiosityRounds, AResultForAnotherSliceIsRefusedAndRetried) {
  Farm farm(scratch("wrong"));
  farm.submit(cubeScene(), 2);
  farm.prepare();
  auto a = farm.lease("w1");
  auto b = farm.lease("w2");
  ASSERT_TRUE(a && b);
  EXPECT_THROW(farm.deliver(*a, farm.shoot(*b)), RadiosityResultRejected);
  const auto task = farm.core().scheduler().task(a->task.id);
  EXPECT_EQ(task.attempts, 1);
  EXPECT_EQ(task.state, scheduler::TaskState::Ready) << "refused, then retried";
  EXPECT_THROW(farm.deliver(*a, farm.shoot(*a)), scheduler::LeaseRefused) << "lease consumed";
}

TEST_F(RadiosityRounds, StaticSequenceIsSolvedOnceForEveryFrame) {
  Farm farm(scratch("sequence"));
  const std::string job = farm.submit(cubeScene(), 2, 2);
  int gates = 0;
  for (const auto& task : farm.core().scheduler().tasksOfKind(job, scheduler::TaskKind::Radiosity))
    gates += scheduler::radiosityInfo(task).gate();
  EXPECT_EQ(gates, 1) << "one solve for the three frames";
  EXPECT_EQ(farm.solve(), reference()) << "the sequence's solve is the still frame's";
  // Every tile of every frame renders with that one solution.
  std::set<std::string> hashes;
  std::set<int> frames;
  while (auto grant = farm.lease("w")) {
    ASSERT_EQ(grant->task.kind, scheduler::TaskKind::Tile);
    hashes.insert(farm.core().assignment(*grant).radiosity_solution_hash());
    frames.insert(grant->task.frame);
  }
  EXPECT_EQ(frames, (std::set<int>{0, 1, 2}));
  EXPECT_EQ(hashes.size(), 1u);
  const auto status = farm.core().status(job);
  ASSERT_EQ(status.radiosity_size(), 1);
  EXPECT_EQ(status.radiosity(0).first_frame(), 0);
  EXPECT_EQ(status.radiosity(0).last_frame(), 2);
}

TEST(RadiosityFrameGroups, FramesWhereAnObjectMovedGetTheirOwnSolve) {
  const v1::Scene scene = cubeWithPanelMovingAtFrameTwo();
  const auto groups = groupRadiosityFrames(scene, {}, {0, 1, 2, 3});
  ASSERT_EQ(groups.solves.size(), 2u) << groups.note;
  EXPECT_EQ(groups.solves[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(groups.solves[1], (std::vector<int>{2, 3}));
  EXPECT_NE(groups.keys[0], groups.keys[1]);
  EXPECT_NE(groups.note.find("2 solves"), std::string::npos) << groups.note;
  // Static: one solve, and the plan line says so.
  const auto still = groupRadiosityFrames(cubeScene(), {}, {0, 1, 2, 3});
  ASSERT_EQ(still.solves.size(), 1u);
  EXPECT_NE(still.note.find("one solve on the farm for 4 frames"), std::string::npos) << still.note;
}

TEST(RadiosityFrameGroups, TheKeyFollowsTheAssetsBytesAndIgnoresTheCamera) {
  const v1::Scene scene = cubeScene();
  const std::vector<AssetHash> assets = {{"maps/wall.png", std::string(64, 'a')}};
  const std::string key = farmSolveKey(scene, assets, 0);
  EXPECT_EQ(key.size(), 64u);
  EXPECT_NE(key, farmSolveKey(scene, {{"maps/wall.png", std::string(64, 'b')}}, 0));
  v1::Scene moved = scene;
  moved.mutable_camera()->mutable_position()->set_x(0.25);
  EXPECT_EQ(key, farmSolveKey(moved, assets, 0)) << "the camera does not reach the radiosity";
  v1::Scene darker = scene;
  darker.mutable_materials(0)->mutable_diffuse()->set_r(0.1);
  EXPECT_NE(key, farmSolveKey(darker, assets, 0));
  // Nothing that radiosity meshes, or an integrator that takes no solution: no farm solve.
  v1::Scene path = scene;
  path.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  EXPECT_TRUE(groupRadiosityFrames(path, assets, {0}).solves.empty());
}

TEST_F(RadiosityRounds, AResubmittedSceneStartsFromTheStoredPreparation) {
  Farm farm(scratch("resubmit"));
  farm.submit(cubeScene(), 2);
  farm.prepare();
  const std::string again = farm.submit(cubeScene(), 2, 0, "", "again");
  bool setup = false;
  int shooters = 0;
  for (const auto& task :
       farm.core().scheduler().tasksOfKind(again, scheduler::TaskKind::Radiosity)) {
    setup |= scheduler::radiosityInfo(task).setup();
    shooters += scheduler::radiosityInfo(task).shooter();
  }
  EXPECT_FALSE(setup) << "prepared again for the same scene and assets";
  EXPECT_EQ(shooters, 2) << "round 0 is out at once";
}

TEST(RadiosityFrameGroups, ObjectsMovingWithinTheShutterAreLeftOutAndSaidSo) {
  v1::Scene scene = cubeWithPanelMovingAtFrameTwo();
  scene.mutable_timeline()->set_shutter_close(1.0 / 24);  // frame 1's shutter sees the motion
  const auto groups = groupRadiosityFrames(scene, {}, {1});
  ASSERT_EQ(groups.solves.size(), 1u);
  EXPECT_NE(groups.note.find("1 object(s) moving within the shutter are left out"),
            std::string::npos)
      << groups.note;
  // Left out: the frame's solve is the cube's without the panel.
  const auto cube = farmRadiosityProblem(cubeScene(), kScenes, 1, false);
  const auto withPanel = farmRadiosityProblem(scene, kScenes, 1, false);
  ASSERT_TRUE(cube && withPanel);
  EXPECT_EQ(withPanel->key, cube->key);
}

TEST_F(RadiosityRounds, TheMasterWritesTheRadiosityViewAfterEveryMergedRound) {
  Farm farm(scratch("snapshots"));
  farm.submit(cubeScene(), 2, 0, "snaps");
  farm.solve({}, 2);
  // Shooters per round: 8; the view is written as EXR and PNG, named by frame and shots.
  for (const char* name : {"frame0000_shots0000008", "frame0000_shots0000016"})
    for (const char* extension : {".exr", ".png"}) {
      const fs::path file = farm.root() / "out" / "snaps" / (std::string(name) + extension);
      EXPECT_TRUE(fs::is_regular_file(file)) << file;
    }
  EXPECT_FALSE(fs::exists(farm.root() / "out" / "snaps" / "frame0000_shots0000024.exr"));
}

TEST_F(RadiosityRounds, AWorkerKeepsItsPartFromRoundToRound) {
  Farm farm(scratch("affinity"));
  farm.submit(cubeScene(), 2);
  farm.prepare();
  auto a = farm.lease("a");
  auto b = farm.lease("b");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(scheduler::radiosityInfo(a->task).part, 0);
  ASSERT_EQ(scheduler::radiosityInfo(b->task).part, 1);
  for (int round = 1; round <= 3; ++round) {
    farm.deliver(*a, farm.shoot(*a));
    farm.deliver(*b, farm.shoot(*b));
    farm.merge();
    // "b" asks first and still gets its part (the same patches, whose rows it holds).
    b = farm.lease("b");
    a = farm.lease("a");
    ASSERT_TRUE(a && b);
    EXPECT_EQ(scheduler::radiosityInfo(b->task).round, round);
    EXPECT_EQ(scheduler::radiosityInfo(b->task).part, 1);
    EXPECT_EQ(scheduler::radiosityInfo(a->task).part, 0);
  }
}

// A worker prefetches its next lease while it shoots. That second long poll must not take the
// part another worker shot last (whose form-factor rows that worker holds), but an idle worker
// takes any part, so the part of a worker that died is still shot.
TEST_F(RadiosityRounds, APrefetchingWorkerLeavesTheOtherWorkersPartToIt) {
  Farm farm(scratch("prefetch"));
  farm.submit(cubeScene(), 2);
  farm.prepare();
  auto a = farm.lease("a");
  auto b = farm.lease("b");
  ASSERT_TRUE(a && b);
  farm.deliver(*a, farm.shoot(*a));
  farm.deliver(*b, farm.shoot(*b));
  farm.merge();
  a = farm.lease("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(scheduler::radiosityInfo(a->task).part, 0);
  EXPECT_FALSE(farm.lease("a")) << "a's prefetch took b's part";
  b = farm.lease("b");
  ASSERT_TRUE(b);
  EXPECT_EQ(scheduler::radiosityInfo(b->task).part, 1);

  // Next round "b" is gone: once "a" holds nothing it takes b's part as well.
  farm.deliver(*a, farm.shoot(*a));
  farm.deliver(*b, farm.shoot(*b));
  farm.merge();
  a = farm.lease("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(scheduler::radiosityInfo(a->task).part, 0);
  EXPECT_FALSE(farm.lease("a"));
  farm.deliver(*a, farm.shoot(*a));
  const auto stolen = farm.lease("a");
  ASSERT_TRUE(stolen);
  EXPECT_EQ(scheduler::radiosityInfo(stolen->task).part, 1);
  EXPECT_EQ(scheduler::radiosityInfo(stolen->task).round, 2);
}

TEST_F(RadiosityRounds, RetriedJobKeepsItsGateAndCarriesOnTheSolve) {
  Farm farm(scratch("retry"));
  const std::string job = farm.submit(cubeScene(), 2);
  farm.solve({}, 1);
  farm.core().scheduler().failJob(job, "a test failure");
  EXPECT_FALSE(farm.core().advanceRadiosity()) << "an ended job's solve waits";
  farm.core().releaseEndedJobs();  // lets go of the solve, which the retry reopens
  EXPECT_EQ(farm.core().status(job).radiosity_size(), 0);
  farm.core().retry(job);
  ASSERT_EQ(farm.core().status(job).radiosity_size(), 1);
  EXPECT_EQ(farm.core().status(job).radiosity(0).rounds(), 1) << "resumed at the merged round";
  // Only shooter tasks are leased: the gate is the master's.
  std::vector<scheduler::LeaseGrant> grants;
  while (auto grant = farm.lease("w")) grants.push_back(*grant);
  ASSERT_FALSE(grants.empty());
  for (const auto& grant : grants) {
    ASSERT_EQ(grant.task.kind, scheduler::TaskKind::Radiosity);
    EXPECT_FALSE(scheduler::radiosityInfo(grant.task).gate());
    farm.deliver(grant, farm.shoot(grant));
  }
  farm.merge();
  EXPECT_EQ(farm.solve(), reference());
}

}  // namespace
}  // namespace tessera::node
