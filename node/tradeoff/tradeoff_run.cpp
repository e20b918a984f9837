#include "node/tradeoff/tradeoff_run.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>

#include "node/tradeoff/pareto_front.h"
#include "renderer/frame_renderer.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {

// What a child process sends back through its pipe (plain data: no allocation across fork).
struct ChildReport {
  int ok = 0;
  double wallSeconds = 0, cpuSeconds = 0;
  uint64_t cameraRays = 0, shadowRays = 0, bounceRays = 0;
  double relMse = 0, rmse = 0, maxAbs = 0, meanTest = 0, meanRef = 0;
  uint64_t pixels = 0;
  char message[2048] = {};
};

double cpuSecondsOfThisProcess() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Runs `work` in a forked child and returns its report. The parent never starts a thread pool,
// so the fork is safe; the child exits with _exit and never returns here.
ChildReport runInChild(const std::function<void(ChildReport&)>& work) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    close(fds[0]);
    ChildReport report;
    try {
      work(report);
      report.ok = 1;
    } catch (const std::exception& e) {
      std::snprintf(report.message, sizeof report.message, "%s", e.what());
    }
    const char* p = reinterpret_cast<const char*>(&report);
    size_t left = sizeof report;
    while (left > 0) {
      ssize_t n = write(fds[1], p, left);
      if (n <= 0) break;
      p += n;
      left -= static_cast<size_t>(n);
    }
    _exit(report.ok ? 0 : 1);
  }
  close(fds[1]);
  ChildReport report;
  char* p = reinterpret_cast<char*>(&report);
  size_t got = 0;
  while (got < sizeof report) {
    ssize_t n = read(fds[0], p + got, sizeof report - got);
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof report) {
    report = ChildReport{};
    std::snprintf(report.message, sizeof report.message, "the render process died (%s %d)",
                  WIFSIGNALED(status) ? "signal" : "exit status",
                  WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
  }
  return report;
}

// Renders `scene` (prepare + render are timed), writes it to `output`.
void renderTimed(const v1::Scene& scene, const std::filesystem::path& assetRoot, int threads,
                 const std::filesystem::path& output, ChildReport& report, ImageBuffer& image) {
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  threads);
  double cpu0 = cpuSecondsOfThisProcess();
  auto start = std::chrono::steady_clock::now();
  auto prepared = prepareFrame(scene, assetRoot, scene.timeline().frame_start());
  RenderStats stats;
  image = renderFrame(*prepared, static_cast<int>(prepared->settings().tileSize), &stats);
  report.wallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.cpuSeconds = cpuSecondsOfThisProcess() - cpu0;
  report.cameraRays = stats.cameraRays;
  report.shadowRays = stats.shadowRays;
  report.bounceRays = stats.bounceRays;
  ExrWriteOptions options;
  options.pixelType = ExrPixelType::Float;  // the measurement must not see half rounding
  writeExrFile(output, image, options);
}

constexpr uint64_t kReferenceSeedOffset = 0x9e3779b97f4a7c15ull;

std::string pointLabel(const std::vector<std::string>& names, const LadderPoint& values) {
  std::string label;
  for (size_t i = 0; i < names.size(); ++i)
    label += fmt::format("{}{}={}", i ? " " : "", names[i], values[i]);
  return label;
}

}  // namespace

std::vector<Knob> defaultTradeoffKnobs() {
  return {Knob{"spp", {"1", "4", "16", "64"}}};
}

TradeoffResult runTradeoff(const TradeoffOptions& options) {
  TradeoffResult result;
  result.scenePath = options.scenePath;
  result.costIsCpu = options.costIsCpu;
  std::vector<Knob> knobs = options.knobs.empty() ? defaultTradeoffKnobs() : options.knobs;
  for (const auto& k : knobs) result.knobNames.push_back(k.name);
  std::vector<LadderPoint> ladder = ladderPoints(knobs);

  v1::Scene base = loadSceneFile(options.scenePath);
  applyOverrides(options.overrides, base);
  std::filesystem::path assetRoot = std::filesystem::absolute(options.scenePath).parent_path();
  std::filesystem::create_directories(options.outDir / "points");

  std::filesystem::path reference = options.referenceExr;
  if (reference.empty()) {
    reference = options.outDir / "reference.exr";
    v1::Scene refScene = base;
    auto* r = refScene.mutable_render();
    r->set_integrator(v1::INTEGRATOR_PATH);
    r->set_samples_per_pixel(options.referenceSpp);
    r->set_adaptive_threshold(0);
    r->set_max_depth(std::max<uint32_t>(effectiveSettings(base).maxDepth, 64));
    // Another seed: with the ladder's own seed a point at N spp would share its first N samples
    // per pixel with the reference, and its error would read too low.
    r->set_seed(effectiveSettings(base).seed + kReferenceSeedOffset);
    if (!options.quiet)
      spdlog::info("tradeoff: rendering the reference ({} spp, path integrator)",
                   options.referenceSpp);
    ChildReport rep = runInChild([&](ChildReport& out) {
      ImageBuffer image;
      renderTimed(refScene, assetRoot, options.threads, reference, out, image);
    });
    if (!rep.ok) throw std::runtime_error(fmt::format("reference render: {}", rep.message));
    result.referenceDescription = fmt::format(
        "{} (path integrator, {} spp, max depth {}, its own seed, rendered in "
        "{:.2f} s wall, {:.2f} s CPU)",
        reference.string(), options.referenceSpp, r->max_depth(), rep.wallSeconds, rep.cpuSeconds);
  } else {
    if (!std::filesystem::is_regular_file(reference))
      throw std::invalid_argument(
          fmt::format("--reference {}: no such file (expected an EXR image)", reference.string()));
    result.referenceDescription = fmt::format("{} (given)", reference.string());
  }

  for (size_t i = 0; i < ladder.size(); ++i) {
    const LadderPoint& values = ladder[i];
    v1::Scene scene = base;
    for (size_t k = 0; k < knobs.size(); ++k) applyKnob(knobs[k].name, values[k], scene);
    std::string label = pointLabel(result.knobNames, values);
    validateScene(scene, fmt::format("tradeoff point {} ({})", i, label));
    auto output = options.outDir / "points" / fmt::format("point_{:03}.exr", i);
    ChildReport rep = runInChild([&](ChildReport& out) {
      ImageBuffer image;
      renderTimed(scene, assetRoot, options.threads, output, out, image);
      ExrImage ref = readExrFile(reference);
      ImageError e;
      try {
        e = compareImages(image, ref.image, options.excludeAbove);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument(fmt::format("reference {}: {} (render it at the scene's --res)",
                                                reference.string(), err.what()));
      }
      out.relMse = e.relMse;
      out.rmse = e.rmse;
      out.maxAbs = e.maxAbs;
      out.meanTest = e.meanTest;
      out.meanRef = e.meanRef;
      out.pixels = e.pixels;
    });
    if (!rep.ok)
      throw std::runtime_error(fmt::format("tradeoff point {} ({}): {}", i, label, rep.message));
    TradeoffRow row;
    row.values = values;
    row.wallSeconds = rep.wallSeconds;
    row.cpuSeconds = rep.cpuSeconds;
    row.cameraRays = rep.cameraRays;
    row.shadowRays = rep.shadowRays;
    row.bounceRays = rep.bounceRays;
    row.error.relMse = rep.relMse;
    row.error.rmse = rep.rmse;
    row.error.maxAbs = rep.maxAbs;
    row.error.meanTest = rep.meanTest;
    row.error.meanRef = rep.meanRef;
    row.error.pixels = rep.pixels;
    if (!options.quiet)
      spdlog::info("tradeoff: [{}/{}] {}: {:.3f} s wall, {:.3f} s CPU, relMSE {:.4g}", i + 1,
                   ladder.size(), label, row.wallSeconds, row.cpuSeconds, row.error.relMse);
    result.rows.push_back(std::move(row));
  }

  std::vector<CostError> points;
  for (size_t i = 0; i < result.rows.size(); ++i)
    points.push_back({result.cost(i), result.rows[i].error.relMse});
  result.front = paretoFront(points);
  return result;
}

}  // namespace tessera::node
