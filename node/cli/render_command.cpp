// `tessera render SCENE -o OUT.exr`: renders frames of a scene to EXR (plus a PNG preview).
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "node/cli/adaptive_options.h"
#include "node/cli/commands.h"
#include "node/cli/local_farm.h"
#include "node/cli/render_options.h"
#include "renderer/frame_renderer.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_output_settings.h"
#include "renderer/image_io/png_preview.h"
#include "renderer/prepared_frame.h"
#include "renderer/radiosity_bridge.h"
#include "renderer/render_limits.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"
#include "scheduler/output_pattern.h"

namespace tessera::node {
namespace {

struct RenderArgs {
  std::string scenePath;
  std::string output;
  std::string preview;
  std::string dither = "floyd-steinberg";
  double gamma = 0;  // 0: sRGB
  double exposure = 0;
  int threads = 0;
  std::string snapshotDir;
  int64_t snapshotEvery = 100;
  bool quiet = false;
  bool inProcess = false;
  int workers = 0;
  std::optional<int> frame;
  RenderOverrides overrides;
  AdaptiveOptions adaptive;
};

// A progress bar with ETA on a terminal, a plain line every 10% otherwise.
class ProgressReporter {
 public:
  explicit ProgressReporter(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr))) {}
  void update(int done, int total) {
    if (quiet_ || total <= 0) return;
    auto now = std::chrono::steady_clock::now();
    double elapsed = std::chrono::duration<double>(now - start_).count();
    double eta = done > 0 ? elapsed * (total - done) / done : 0;
    int percent = 100 * done / total;
    if (tty_) {
      int bar = 30 * done / total;
      std::fprintf(stderr, "\r[%-30s] %3d%% %d/%d tiles, %.1fs elapsed, ETA %.1fs",
                   std::string(bar, '#').c_str(), percent, done, total, elapsed, eta);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (percent / 10 != lastDecile_ || done == total) {
      lastDecile_ = percent / 10;
      std::fprintf(stderr, "progress: %d%% (%d/%d tiles), %.1fs elapsed, ETA %.1fs\n", percent,
                   done, total, elapsed, eta);
    }
  }

 private:
  bool quiet_, tty_;
  int lastDecile_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The farm's own naming, so in-process and farm renders put frames and previews in one place.
std::string framePath(const std::string& pattern, int frame) {
  return scheduler::framePath(pattern, frame, /*severalFrames=*/false);
}

DisplayMapping displayMapping(const RenderArgs& args) {
  DisplayMapping mapping;
  if (args.gamma > 0) {
    mapping.transfer = TransferFunction::Gamma;
    mapping.gamma = static_cast<float>(args.gamma);
  }
  mapping.exposureStops = static_cast<float>(args.exposure);
  mapping.dither = args.dither == "none"      ? Dither::None
                   : args.dither == "ordered" ? Dither::Ordered
                                              : Dither::FloydSteinberg;
  return mapping;
}

// The default path: a local farm (in-process master, worker threads, real gRPC on loopback).
int runOnLocalFarm(const RenderArgs& args, const v1::Scene& scene, const std::vector<int>& frames) {
  LocalFarmOptions options;
  options.scenePath = args.scenePath;
  options.scene = scene;
  options.output = args.output;
  options.frameStart = frames.front();
  options.frameEnd = frames.back();
  options.workers = args.workers;
  options.threads = args.threads;
  options.writePreview = false;  // written below with this command's display mapping
  options.quiet = args.quiet;
  options.adaptive = adaptiveSampling(args.adaptive);
  LocalFarmReport report;
  int rc = runLocalFarm(options, &report);
  if (rc != 0) {
    spdlog::error("render failed: {}", report.error.empty() ? "see the log above" : report.error);
    return rc;
  }
  for (int f : frames) {
    std::string out = framePath(args.output, f);
    if (!args.preview.empty()) {
      std::string png = framePath(args.preview, f);
      writePngPreviewFromExr(png, out, displayMapping(args));
      if (!args.quiet) spdlog::info("frame {}: wrote preview {}", f, png);
    }
    if (!args.quiet) spdlog::info("frame {}: wrote {}", f, out);
  }
  if (!args.quiet) spdlog::info("local farm: {} tile renders", report.tilesRendered);
  return 0;
}

int runRender(const RenderArgs& args) {
  v1::Scene scene = loadSceneFile(args.scenePath);
  applyOverrides(args.overrides, scene);
  std::filesystem::path assetRoot = std::filesystem::absolute(args.scenePath).parent_path();
  std::unique_ptr<tbb::global_control> threads;
  if (args.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    args.threads);
  std::vector<int> frames;
  const auto& tl = scene.timeline();
  bool sequence = args.output.find('#') != std::string::npos;
  if (args.frame) {
    frames.push_back(*args.frame);
  } else if (sequence) {
    for (int f = tl.frame_start(); f <= std::max(tl.frame_start(), tl.frame_end()); ++f)
      frames.push_back(f);
  } else {
    frames.push_back(tl.frame_start());
  }
  // The farm's limits, checked here too, so in-process and local-farm renders accept the same.
  if (auto violation =
          findLimitViolation(scene, frames.front(), frames.back(), RenderLimits{}, "scene."))
    throw SceneError(args.scenePath + ": " + violation->field + ": " + violation->message);
  if (!args.inProcess && args.snapshotDir.empty()) return runOnLocalFarm(args, scene, frames);
  if (args.adaptive.targetError)
    throw std::invalid_argument(
        "--target-error: adaptive sample passes are scheduled by the farm; drop --in-process "
        "and --radiosity-snapshots");
  const ExrWriteOptions options = exrWriteOptions(scene.render().output());
  for (int f : frames) {
    auto start = std::chrono::steady_clock::now();
    std::shared_ptr<const PreparedFrame> prepared;
    if (!args.snapshotDir.empty()) {
      // Progressive radiosity shown after every few shots, as images in the snapshot folder.
      std::filesystem::create_directories(args.snapshotDir);
      RadiositySnapshots snaps;
      snaps.every = args.snapshotEvery;
      snaps.show = [&](const PreparedFrame& partial, int64_t shots) {
        ImageBuffer img = renderFrame(partial, static_cast<int>(partial.settings().tileSize));
        auto base = std::filesystem::path(args.snapshotDir) /
                    fmt::format("frame{:04d}_shots{:07d}", f, shots);
        writeExrFile(base.string() + ".exr", img, options);
        writePngPreview(base.string() + ".png", img, displayMapping(args));
        if (!args.quiet)
          spdlog::info("radiosity snapshot after {} shots: {}.png", shots, base.string());
      };
      prepared = prepareFrame(scene, assetRoot, f, &snaps);
    } else {
      prepared = prepareFrame(scene, assetRoot, f);
    }
    const PreparedFrame& frame = *prepared;
    for (const auto& w : frame.warnings()) spdlog::warn("{}", w);
    if (!args.quiet)
      for (const auto& n : frame.plan().notes) spdlog::info("plan: {}", n);
    RenderStats stats;
    ProgressReporter progress(args.quiet);
    ImageBuffer image = renderFrame(frame, static_cast<int>(frame.settings().tileSize), &stats,
                                    [&](int d, int t) { progress.update(d, t); });
    std::string out = framePath(args.output, f);
    auto report = writeExrFile(out, image, options);
    if (report.switchedToFloat)
      spdlog::warn("{}: values beyond half range; the file is stored as float", out);
    if (report.valuesClamped)
      spdlog::warn("{}: {} values clamped to half range", out, report.valuesClamped);
    if (stats.nonFiniteSamples)
      spdlog::warn("{} non-finite sample(s) were dropped", stats.nonFiniteSamples.load());
    if (!args.preview.empty()) {
      DisplayMapping mapping = displayMapping(args);
      std::string png = framePath(args.preview, f);
      writePngPreview(png, image, mapping);
      if (!args.quiet) spdlog::info("frame {}: wrote preview {}", f, png);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!args.quiet)
      spdlog::info(
          "frame {}: wrote {} ({}x{}, {} samples, {} camera + {} shadow + {} bounce rays, "
          "{:.2f}s)",
          f, out, image.width, image.height, stats.samples.load(), stats.cameraRays.load(),
          stats.shadowRays.load(), stats.bounceRays.load(), secs);
  }
  return 0;
}

}  // namespace

void registerRenderCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene (.txtpb, .json or .obj) to EXR");
  cmd->add_option("scene", args->scenePath, "Scene file")->required();
  cmd->add_option("-o,--output", args->output, "Output EXR (use #### for frame numbers)")
      ->required();
  cmd->add_option("--preview", args->preview, "Also write a PNG preview (#### for frames)");
  cmd->add_option("--dither", args->dither, "PNG dither: floyd-steinberg, ordered or none")
      ->check(CLI::IsMember({"floyd-steinberg", "ordered", "none"}));
  cmd->add_option("--gamma", args->gamma, "PNG transfer: a plain gamma instead of sRGB")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--exposure", args->exposure, "PNG exposure in stops");
  cmd->add_option("--threads", args->threads,
                  "Render threads in all, in-process and on the local farm (default: one per core)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--frame", args->frame, "Render only this frame");
  cmd->add_flag("--quiet", args->quiet, "Print only warnings and errors");
  cmd->add_option("--radiosity-snapshots", args->snapshotDir,
                  "Write the progressive radiosity solution's view after every few shots here "
                  "(renders in-process)");
  cmd->add_option("--snapshot-every", args->snapshotEvery, "Shots between radiosity snapshots")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--in-process", args->inProcess,
                "Render in this process without the local farm (same pixels)");
  cmd->add_option(
         "--workers", args->workers,
         "Local farm workers sharing the --threads threads, the first ones one more when uneven "
         "(default: one; at most --threads)")
      ->check(CLI::Range(1, 1024));
  addRenderOverrideFlags(*cmd, args->overrides);
  addAdaptiveFlags(*cmd, args->adaptive);
  cmd->callback([args, &exitCode]() {
    try {
      exitCode = runRender(*args);
    } catch (const SceneError& e) {
      exitCode = 2;
      throw;
    } catch (const std::invalid_argument& e) {
      exitCode = 2;
      throw;
    }
  });
}

}  // namespace tessera::node
