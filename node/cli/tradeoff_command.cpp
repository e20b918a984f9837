// `tessera tradeoff SCENE -o DIR`: renders a ladder of quality settings, measures each against a
// reference, and writes DIR/tradeoff.csv, DIR/tradeoff.png (gnuplot) and DIR/summary.txt.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>

#include "node/cli/commands.h"
#include "node/cli/render_options.h"
#include "node/tradeoff/tradeoff_report.h"
#include "node/tradeoff/tradeoff_run.h"
#include "renderer/scene_error.h"

namespace tessera::node {
namespace {

struct TradeoffArgs {
  TradeoffOptions options;
  std::vector<std::string> knobs;
  std::vector<double> targets;
  std::string timeMeasure = "wall";
};

int runTradeoffCommand(TradeoffArgs& args) {
  args.options.costIsCpu = args.timeMeasure == "cpu";
  for (const auto& text : args.knobs) args.options.knobs.push_back(parseKnob(text));
  ladderPoints(args.options.knobs);  // refuses duplicates and oversized ladders before rendering
  TradeoffResult result = runTradeoff(args.options);
  const auto& dir = args.options.outDir;
  writeTradeoffCsv(dir / "tradeoff.csv", result);
  std::string summary =
      tradeoffSummary(result, args.targets.empty() ? defaultErrorTargets() : args.targets);
  std::string plotProblem = drawTradeoffPlot(dir, result);
  if (!plotProblem.empty()) {
    spdlog::warn("no plot: {}", plotProblem);
    summary += fmt::format("\nno plot: {}\n", plotProblem);
  }
  std::ofstream(dir / "summary.txt") << summary;
  if (!args.options.quiet) {
    fmt::print("{}", summary);
    spdlog::info("wrote {}, {}{}", (dir / "tradeoff.csv").string(), (dir / "summary.txt").string(),
                 plotProblem.empty() ? ", " + (dir / "tradeoff.png").string() : "");
  }
  return 0;
}

}  // namespace

void registerTradeoffCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<TradeoffArgs>();
  auto& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "tradeoff", "Measure error against render time over a ladder of quality settings");
  cmd->add_option("scene", o.scenePath, "Scene file")->required();
  cmd->add_option("-o,--output", o.outDir, "Directory for the CSV, plot, summary and images")
      ->required();
  auto* ref = cmd->add_option("--reference", o.referenceExr, "Reference EXR to measure against");
  cmd->add_option("--reference-spp", o.referenceSpp,
                  "Samples of the path-traced reference (written to DIR/reference.exr)")
      ->check(CLI::Range(1u, 1u << 20))
      ->excludes(ref);
  cmd->add_option(
         "--knob", args->knobs,
         "NAME=v1,v2,... (spp, adaptive-threshold, light-zones, max-depth, patch-size, "
         "shooting-threshold, hemicube-resolution, integrator, quality); repeat for a grid")
      ->allow_extra_args(false);
  cmd->add_option("--target", args->targets, "relMSE targets for the summary (repeatable)")
      ->check(CLI::PositiveNumber)
      ->allow_extra_args(false);
  cmd->add_option("--exclude-above", o.excludeAbove,
                  "Leave out pixels whose reference has a channel at or above this");
  cmd->add_option("--threads", o.threads, "Threads per render (default all cores)")
      ->check(CLI::Range(1, 4096));
  auto* cost =
      cmd->add_option("--time", args->timeMeasure,
                      "Time the front and plot rank by: wall or cpu (for loaded machines)");
  cost->check(CLI::IsMember({"wall", "cpu"}));
  cmd->add_flag("--quiet", o.quiet, "Print only warnings and errors");
  addRenderOverrideFlags(*cmd, o.overrides);
  cmd->callback([args, &exitCode]() {
    try {
      exitCode = runTradeoffCommand(*args);
    } catch (const SceneError&) {
      exitCode = 2;
      throw;
    } catch (const std::invalid_argument&) {
      exitCode = 2;
      throw;
    }
  });
}

}  // namespace tessera::node
