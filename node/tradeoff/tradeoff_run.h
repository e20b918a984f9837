#pragma once
// Runs a tradeoff ladder: each point is rendered in a fresh child process (so no cache, such as
// the process-wide radiosity solution cache, is shared between points and each point's CPU time
// is its own), timed, and measured against a reference image.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "node/cli/render_options.h"
#include "node/tradeoff/tradeoff_knobs.h"
#include "renderer/image_metrics.h"

namespace tessera::node {

struct TradeoffOptions {
  std::string scenePath;
  std::filesystem::path outDir;
  std::string referenceExr;      // given reference; empty: render one with the path integrator
  uint32_t referenceSpp = 1024;  // samples of the rendered reference
  std::vector<Knob> knobs;       // empty: spp=1,4,16,64
  RenderOverrides overrides;     // applied to the scene before the knobs (and to the reference)
  int threads = 0;               // per render; 0: all cores
  double excludeAbove = 1e30;    // compareImages: leave out pixels whose reference is this bright
  bool quiet = false;
  bool costIsCpu = false;  // rank by CPU seconds instead of wall seconds (shared machines)
};

struct TradeoffRow {
  LadderPoint values;  // one per knob
  double wallSeconds = 0;
  double cpuSeconds = 0;  // user + system of the render's process (all its threads)
  uint64_t cameraRays = 0, shadowRays = 0, bounceRays = 0;
  ImageError error;
  uint64_t rays() const { return cameraRays + shadowRays + bounceRays; }
};

struct TradeoffResult {
  std::string scenePath;
  std::string referenceDescription;  // the file, and how it was made
  std::vector<std::string> knobNames;
  std::vector<TradeoffRow> rows;
  bool costIsCpu = false;     // the time below is CPU seconds, not wall seconds
  std::vector<size_t> front;  // rows on the Pareto front of (time, relMSE), fastest first
  double cost(size_t row) const { return costIsCpu ? rows[row].cpuSeconds : rows[row].wallSeconds; }
  const char* costName() const { return costIsCpu ? "CPU seconds" : "wall seconds"; }
};

// The default ladder when no knob is given.
std::vector<Knob> defaultTradeoffKnobs();

// Throws std::invalid_argument or tessera::SceneError on bad input, std::runtime_error when a
// render fails (naming the ladder point).
TradeoffResult runTradeoff(const TradeoffOptions& options);

}  // namespace tessera::node
