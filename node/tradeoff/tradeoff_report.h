#pragma once
// The outputs of `tessera tradeoff`: the CSV table, the text summary and the gnuplot plot.
#include <filesystem>
#include <string>
#include <vector>

#include "node/tradeoff/tradeoff_run.h"

namespace tessera::node {

// Columns: point, one per knob, wall_seconds, cpu_seconds, rays, camera_rays, shadow_rays,
// bounce_rays, relmse, rmse, max_abs, pareto (1 on the front). One row per ladder point.
void writeTradeoffCsv(const std::filesystem::path& path, const TradeoffResult& result);

// The default relMSE targets of the summary.
std::vector<double> defaultErrorTargets();

// For each relMSE target, the fastest point reaching it; then the Pareto front.
std::string tradeoffSummary(const TradeoffResult& result, const std::vector<double>& targets);

// The gnuplot program drawing relMSE against wall seconds on log-log axes into `pngName`
// (relative to the directory gnuplot runs in), with the Pareto front as a line.
std::string tradeoffGnuplotScript(const TradeoffResult& result, const std::string& pngName);

// gnuplot on PATH (or $TESSERA_GNUPLOT when set), or empty when there is none.
std::string findGnuplot();

// Writes DIR/tradeoff.gp and runs gnuplot in DIR to draw DIR/tradeoff.png. Returns an empty
// string on success, otherwise why no plot was drawn.
std::string drawTradeoffPlot(const std::filesystem::path& dir, const TradeoffResult& result);

}  // namespace tessera::node
