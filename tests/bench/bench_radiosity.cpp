// Radiosity benchmarks on the Cornell box: time to 1% unshot energy at about 1k, 4k and 16k
// patches (shots/s, visibility rays/s), the cost of one shot as the patch count grows, and
// Gauss-Seidel against progressive refinement as error against time.
//
// The box is read from $TESSERA_CORNELL_BOX or ../shared/scenes/cornell-box/cornell_box.obj
// (Kd -> rho, Ke radiance -> E = pi Ke); without the file the quad room of the tests is used.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <tiny_obj_loader.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>

#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/shooting_round.h"
#include "tests/radiosity/test_scenes.h"

namespace tessera::radiosity {
namespace {

// One surface per (object, material) of the OBJ file.
std::vector<RadiositySurface> readObj(const std::filesystem::path& path) {
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  if (!reader.ParseFromFile(path.string(), config)) return {};
  const auto& attrib = reader.GetAttrib();
  const auto& materials = reader.GetMaterials();
  std::vector<RadiositySurface> surfaces;
  for (const auto& shape : reader.GetShapes()) {
    std::map<int, size_t> surfaceOfMaterial;
    std::map<std::pair<size_t, int>, uint32_t> vertexOf;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const int material = shape.mesh.material_ids[f];
      auto [it, added] = surfaceOfMaterial.try_emplace(material, surfaces.size());
      if (added) {
        RadiositySurface s;
        s.name = shape.name;
        if (material >= 0) {
          const auto& m = materials[material];
          s.reflectivity = Imath::C3f(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
          const float pi = std::numbers::pi_v<float>;
          s.emission = Imath::C3f(m.emission[0], m.emission[1], m.emission[2]) * pi;
        }
        surfaces.push_back(s);
      }
      RadiositySurface& s = surfaces[it->second];
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const int v = shape.mesh.indices[3 * f + k].vertex_index;
        auto [vit, fresh] = vertexOf.try_emplace({it->second, v}, s.positions.size());
        if (fresh)
          s.positions.emplace_back(attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                                   attrib.vertices[3 * v + 2]);
        tri[k] = vit->second;
      }
      s.triangles.push_back(tri);
    }
  }
  return surfaces;
}

const std::vector<RadiositySurface>& cornellBox() {
  static const std::vector<RadiositySurface> box = [] {
    const char* env = std::getenv("TESSERA_CORNELL_BOX");
    const std::filesystem::path path = env ? std::filesystem::path(env)
                                           : std::filesystem::path(TESSERA_BENCH_SOURCE_DIR) /
                                                 "../shared/scenes/cornell-box/cornell_box.obj";
    auto surfaces = readObj(path);
    if (surfaces.empty()) {
      spdlog::warn("bench_radiosity: {} not readable, using the quad room", path.string());
      surfaces = testing::cornellLikeRoom();
    }
    return surfaces;
  }();
  return box;
}

// The patch size that gives about `target` patches (bisection on the meshing itself).
double patchSizeFor(int target) {
  static std::map<int, double> memo;
  if (auto it = memo.find(target); it != memo.end()) return it->second;
  double lo = 1e-3, hi = 1e4;
  for (int k = 0; k < 40; ++k) {
    const double mid = std::sqrt(lo * hi);
    const size_t n = buildPatchMesh(cornellBox(), mid, int64_t{1} << 24).patches.size();
    (static_cast<int>(n) > target ? lo : hi) = mid;
  }
  return memo[target] = hi;
}

RadiositySettings benchSettings(int targetPatches, FormFactorMethod method) {
  RadiositySettings s;
  s.patchSize = patchSizeFor(targetPatches);
  s.method = method;
  s.shootingThreshold = 0.01;
  return s;
}

void BM_ProgressiveToOnePercent(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  const auto method = static_cast<FormFactorMethod>(state.range(1));
  const RadiositySettings s = benchSettings(static_cast<int>(state.range(0)), method);
  RadiositySolution solution;
  for (auto _ : state) solution = solveRadiosity(cornellBox(), s);
  const double shots = static_cast<double>(solution.report.shots);
  const double rays = static_cast<double>(solution.report.raysTraced);
  state.counters["patches"] = static_cast<double>(solution.patchCount());
  state.counters["shots"] = shots;
  state.counters["shots_per_s"] = benchmark::Counter(shots, benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  state.counters["unshot_pct"] = 100.0 * solution.report.unshotFraction;
  state.SetLabel(toString(method));
}
BENCHMARK(BM_ProgressiveToOnePercent)
    ->ArgsProduct({{1000, 4000, 16000}, {0}})
    ->Args({1000, 1})
    ->Args({4000, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One shot with its form factors computed afresh (no row cache), as the patch count grows.
void BM_ShotCost(benchmark::State& state) {
  const auto method = static_cast<FormFactorMethod>(state.range(1));
  const RadiositySettings s = benchSettings(static_cast<int>(state.range(0)), method);
  const PatchMesh mesh = buildPatchMesh(cornellBox(), s.patchSize, s.maxPatches);
  const PatchScene scene(mesh);
  const auto calculator = makeFormFactorCalculator(scene, s);
  const FormFactorRows rows(*calculator, mesh.shooters.size(), mesh.patches.size(), 0);
  RadiosityState radiosity = RadiosityState::initial(mesh);
  int64_t shots = 0;
  const uint64_t raysBefore = scene.raysTraced();
  for (auto _ : state) {
    const auto shooters = chooseShooters(mesh, radiosity, 1);
    if (shooters.empty()) break;
    applyRound(mesh, radiosity, shootRound(mesh, rows, radiosity, shooters));
    ++shots;
  }
  state.counters["patches"] = static_cast<double>(mesh.patches.size());
  state.counters["rays_per_shot"] =
      static_cast<double>(scene.raysTraced() - raysBefore) / std::max<int64_t>(shots, 1);
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(scene.raysTraced() - raysBefore), benchmark::Counter::kIsRate);
  state.SetLabel(toString(method));
}
BENCHMARK(BM_ShotCost)
    ->ArgsProduct({{1000, 4000, 16000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// Area-weighted relative RMS difference of B (sum of channels) to a reference.
double relativeRms(const PatchMesh& mesh, const RadiositySolution& a, const RadiositySolution& ref,
                   bool withAmbient) {
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    Imath::C3f b = a.patchRadiosity[i];
    if (withAmbient) b += a.patchReflectivity[i] * a.ambient;
    const double r = channelSum(toRgbD(ref.patchRadiosity[i]));
    const double d = channelSum(toRgbD(b)) - r;
    num += mesh.patches[i].area * d * d;
    den += mesh.patches[i].area * r * r;
  }
  return std::sqrt(num / den);
}

// Error against time at about 1k patches: progressive with thresholds 10%..0.1%, Gauss-Seidel
// with 1..32 sweeps; each against its own solver converged far (the two converged solutions
// differ by the patch-level reciprocity of the form factors, reported as gs_vs_progressive).
void BM_ErrorVsTime(benchmark::State& state) {
  spdlog::set_level(spdlog::level::err);
  const bool gaussSeidel = state.range(0) == 1;
  RadiositySettings s = benchSettings(1000, FormFactorMethod::kHemicube);
  s.solver = gaussSeidel ? RadiositySolver::kGaussSeidel : RadiositySolver::kProgressive;
  static std::map<int, RadiositySolution> references;
  auto reference = [&](RadiositySolver solver) -> const RadiositySolution& {
    auto it = references.find(static_cast<int>(solver));
    if (it == references.end()) {
      RadiositySettings r = s;
      r.solver = solver;
      r.shootingThreshold = 1e-6;
      r.tolerance = 1e-9;
      r.maxIterations = 10000;
      it = references.emplace(static_cast<int>(solver), solveRadiosity(cornellBox(), r)).first;
    }
    return it->second;
  };
  const RadiositySolution& own = reference(s.solver);
  if (gaussSeidel) {
    s.maxIterations = static_cast<int>(state.range(1));
    s.tolerance = 1e-12;
  } else {
    s.shootingThreshold = 1.0 / static_cast<double>(state.range(1));
  }
  RadiositySolution solution;
  for (auto _ : state) solution = solveRadiosity(cornellBox(), s);
  const PatchMesh mesh = buildPatchMesh(cornellBox(), s.patchSize, s.maxPatches);
  state.counters["patches"] = static_cast<double>(mesh.patches.size());
  state.counters["rel_rms_error"] = relativeRms(mesh, solution, own, false);
  if (!gaussSeidel) state.counters["rel_rms_with_ambient"] = relativeRms(mesh, solution, own, true);
  state.counters["gs_vs_progressive"] =
      relativeRms(mesh, reference(RadiositySolver::kProgressive),
                  reference(RadiositySolver::kGaussSeidel), false);
  state.SetLabel(gaussSeidel ? "gauss-seidel sweeps" : "progressive 1/threshold");
}
BENCHMARK(BM_ErrorVsTime)
    ->ArgsProduct({{0}, {10, 30, 100, 300, 1000}})
    ->ArgsProduct({{1}, {1, 2, 4, 8, 16, 32}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace tessera::radiosity

BENCHMARK_MAIN();
