// Where the cheap hybrid's radiosity solve spends its time (issue 11, goal 4): the frame's
// radiosity input, the key, meshing, the patch scene's BVH, the initial state, progressive
// refinement (form-factor rows and shots) and the solution, each timed on its own, then the whole
// solve with its process CPU time. Also how the shot power is spread over the shooters (what a
// ray budget by power could save). Run by hand:
//   build/tests/bench/cheap_solve_phases [scene.txtpb] [threads]   (default: the Cornell box, 2)
// The scene's radiosity settings are kept; the integrator is auto at 4 samples per pixel.
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "renderer/prepared_frame.h"
#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/point_light_irradiance.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/shooting_round.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/radiosity_bridge.h"
#include "renderer/render_plan.h"
#include "renderer/scene_loader.h"

namespace {
using namespace tessera;
using Clock = std::chrono::steady_clock;

double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
double msSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count() * 1e3;
}
}  // namespace

int main(int argc, char** argv) {
  const char* path =
      argc > 1 ? argv[1] : TESSERA_BENCH_SOURCE_DIR "/scenes/cornell-box/cornell_box.txtpb";
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
  v1::Scene scene = loadSceneFile(path);
  scene.mutable_render()->set_integrator(v1::INTEGRATOR_AUTO);
  scene.mutable_render()->set_samples_per_pixel(4);
  const auto build = buildFrame(scene, std::filesystem::path(path).parent_path(), 0);
  const RenderPlan plan = planFrame(scene, 0, summarizeGeometry(scene, build->geometry));
  for (int rep = 0; rep < 3; ++rep) {
    auto t = Clock::now();
    const RadiosityInput input = radiosityInput(*build);
    const auto settings =
        radiositySettingsFor(scene.render().radiosity(), plan.cheapRadiosity, input);
    const double tInput = msSince(t);
    t = Clock::now();
    const uint64_t key = radiosity::solutionKey(input.surfaces, settings, input.pointLights);
    const double tKey = msSince(t);
    t = Clock::now();
    const auto mesh = radiosity::buildPatchMesh(input.surfaces, settings.patchSize,
                                                settings.maxPatches, settings.shooterGroup);
    const double tMesh = msSince(t);
    t = Clock::now();
    const radiosity::PatchScene patchScene(mesh);
    const double tScene = msSince(t);
    t = Clock::now();
    const auto calculator = radiosity::makeFormFactorCalculator(patchScene, settings);
    const radiosity::FormFactorRows rows(*calculator, mesh.shooters.size(), mesh.patches.size(),
                                         settings.rowCacheBytes);
    auto initial = radiosity::RadiosityState::initial(
        mesh, radiosity::pointLightIrradiance(patchScene, input.pointLights));
    const double tInitial = msSince(t);
    t = Clock::now();
    radiosity::SolveReport report;
    const auto state = radiosity::solveProgressive(mesh, rows, settings, initial, report);
    const double tSolve = msSince(t);
    t = Clock::now();
    const auto solution = radiosity::makeSolution(mesh, state, report, key);
    const double tSolution = msSince(t);
    t = Clock::now();
    const double cpu = cpuMs();
    radiosity::solveRadiosity(input.surfaces, input.pointLights, settings);
    std::printf(
        "phases (ms): input %.1f, key %.1f, mesh %.1f, patch scene %.1f, initial %.1f, "
        "progressive %.1f, solution %.1f; whole solve %.1f wall, %.1f cpu; %zu patches, %zu "
        "shooters, %lld "
        "shots in %lld rounds, %llu rows, %llu rays\n",
        tInput, tKey, tMesh, tScene, tInitial, tSolve, tSolution, msSince(t), cpuMs() - cpu,
        mesh.patches.size(), mesh.shooters.size(), static_cast<long long>(report.shots),
        static_cast<long long>(report.rounds), static_cast<unsigned long long>(report.rowsComputed),
        static_cast<unsigned long long>(patchScene.raysTraced()));
  }
  // The shot power per shooter (all its shots), and how a budget by power could be spread.
  const RadiosityInput input = radiosityInput(*build);
  const auto settings =
      radiositySettingsFor(scene.render().radiosity(), plan.cheapRadiosity, input);
  const auto mesh = radiosity::buildPatchMesh(input.surfaces, settings.patchSize,
                                              settings.maxPatches, settings.shooterGroup);
  const radiosity::PatchScene patchScene(mesh);
  const auto calculator = radiosity::makeFormFactorCalculator(patchScene, settings);
  const radiosity::FormFactorRows rows(*calculator, mesh.shooters.size(), mesh.patches.size(),
                                       settings.rowCacheBytes);
  radiosity::ProgressiveRounds solve(
      mesh, settings,
      radiosity::RadiosityState::initial(
          mesh, radiosity::pointLightIrradiance(patchScene, input.pointLights)));
  std::vector<double> power(mesh.shooters.size(), 0.0);
  uint64_t contributions = 0;
  while (!solve.done()) {
    const auto shooters = solve.nextShooters();
    const auto delta = radiosity::shootRound(mesh, rows, solve.progress().state, shooters);
    for (size_t k = 0; k < shooters.size(); ++k) {
      power[shooters[k]] += radiosity::channelSum(delta.energy[k].leaving);
      contributions += rows.row(shooters[k])->seen.size();
    }
    solve.apply(delta);
  }
  double sum = 0.0;
  for (double p : power) sum += p;
  std::sort(power.rbegin(), power.rend());
  std::printf("shot contributions %llu; landed fraction %.3f; shot power of the top shooters:",
              static_cast<unsigned long long>(contributions), solve.report().landedFraction);
  double running = 0.0;
  for (size_t k = 0; k < power.size(); ++k) {
    running += power[k];
    if (k + 1 == 1 || k + 1 == 16 || k + 1 == 64 || k + 1 == 256 || k + 1 == 512)
      std::printf(" %zu: %.3f", k + 1, running / sum);
  }
  std::printf("\n");
}
