#include "node/tradeoff/tradeoff_report.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "node/tradeoff/pareto_front.h"

namespace tessera::node {
namespace {

std::string label(const TradeoffResult& result, size_t row) {
  std::string text;
  for (size_t k = 0; k < result.knobNames.size(); ++k)
    text += fmt::format("{}{}={}", k ? " " : "", result.knobNames[k], result.rows[row].values[k]);
  return text;
}

bool onFront(const TradeoffResult& result, size_t row) {
  for (size_t f : result.front)
    if (f == row) return true;
  return false;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
}

}  // namespace

void writeTradeoffCsv(const std::filesystem::path& path, const TradeoffResult& result) {
  std::string csv = "point";
  for (const auto& name : result.knobNames) csv += "," + name;
  csv +=
      ",wall_seconds,cpu_seconds,rays,camera_rays,shadow_rays,bounce_rays,relmse,rmse,max_abs,"
      "pareto\n";
  for (size_t i = 0; i < result.rows.size(); ++i) {
    const auto& r = result.rows[i];
    csv += fmt::format("{}", i);
    for (const auto& v : r.values) csv += "," + v;
    csv += fmt::format(",{:.6f},{:.6f},{},{},{},{},{:.8g},{:.8g},{:.8g},{}\n", r.wallSeconds,
                       r.cpuSeconds, r.rays(), r.cameraRays, r.shadowRays, r.bounceRays,
                       r.error.relMse, r.error.rmse, r.error.maxAbs, onFront(result, i) ? 1 : 0);
  }
  writeText(path, csv);
}

std::vector<double> defaultErrorTargets() {
  return {0.1, 0.03, 0.01, 0.003, 0.001};
}

std::string tradeoffSummary(const TradeoffResult& result, const std::vector<double>& targets) {
  std::vector<CostError> points;
  for (size_t i = 0; i < result.rows.size(); ++i)
    points.push_back({result.cost(i), result.rows[i].error.relMse});
  std::string text =
      fmt::format("scene: {}\nreference: {}\npoints: {}\ntime measure: {}\n\n", result.scenePath,
                  result.referenceDescription, result.rows.size(), result.costName());
  text +=
      fmt::format("fastest setting reaching each error target (relMSE, {}):\n", result.costName());
  for (double target : targets) {
    auto best = cheapestReaching(points, target);
    if (best)
      text += fmt::format("  relMSE <= {:g}: {} in {:.3f} s wall, {:.3f} s CPU (relMSE {:.4g})\n",
                          target, label(result, *best), result.rows[*best].wallSeconds,
                          result.rows[*best].cpuSeconds, result.rows[*best].error.relMse);
    else
      text += fmt::format("  relMSE <= {:g}: not reached by any point\n", target);
  }
  text += "\nPareto front (no other point is both faster and more accurate), fastest first:\n";
  for (size_t f : result.front) {
    const auto& r = result.rows[f];
    text += fmt::format("  {}: {:.3f} s wall, {:.3f} s CPU, {} rays, relMSE {:.4g}, RMSE {:.4g}\n",
                        label(result, f), r.wallSeconds, r.cpuSeconds, r.rays(), r.error.relMse,
                        r.error.rmse);
  }
  return text;
}

std::string tradeoffGnuplotScript(const TradeoffResult& result, const std::string& pngName) {
  // Log axes cannot show a zero or non-finite value; such points are left out of the plot.
  auto plottable = [&](size_t i) {
    const auto& r = result.rows[i];
    return result.cost(i) > 0 && r.error.relMse > 0 && std::isfinite(r.error.relMse);
  };
  std::ostringstream gp;
  gp << "# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.\n";
  // Points are numbered as in the CSV; the numbers are listed with their settings at the right
  // (full labels beside the points overlap as soon as points cluster).
  gp << "set terminal pngcairo size 1200,680 noenhanced font 'sans,10'\n";
  gp << "set output '" << pngName << "'\n";
  gp << "set logscale xy\nset grid xtics ytics mxtics mytics\n";
  gp << "set xlabel '" << result.costName() << " (prepare + render)'\nset ylabel 'relative MSE'\n";
  std::string title = result.scenePath;
  for (char& c : title)
    if (c == '\'') c = '"';
  gp << "set title 'error against time: " << title << "'\n";
  gp << "set key top right\nset rmargin at screen 0.66\n";
  constexpr size_t kListed = 40;  // the list's room at font size 8
  for (size_t i = 0; i < result.rows.size() && i < kListed; ++i)
    gp << fmt::format("set label {} \"{}{}: {}\" at screen 0.68, screen {:.4f} font ',8'\n", i + 1,
                      onFront(result, i) ? "* " : "  ", i, label(result, i),
                      0.93 - 0.021 * static_cast<double>(i));
  if (result.rows.size() > kListed)
    gp << fmt::format(
        "set label {} \"... (see tradeoff.csv)\" at screen 0.68, screen {:.4f} "
        "font ',8'\n",
        kListed + 1, 0.93 - 0.021 * static_cast<double>(kListed));
  gp << fmt::format(
      "set label {} \"* on the Pareto front\" at screen 0.68, screen 0.97 "
      "font ',8'\n",
      kListed + 2);
  gp << "$points << EOD\n";
  for (size_t i = 0; i < result.rows.size(); ++i)
    if (plottable(i))
      gp << fmt::format("{:.6g} {:.6g} {}\n", result.cost(i), result.rows[i].error.relMse, i);
  gp << "EOD\n$front << EOD\n";
  for (size_t f : result.front)
    if (plottable(f))
      gp << fmt::format("{:.6g} {:.6g}\n", result.cost(f), result.rows[f].error.relMse);
  gp << "EOD\n";
  gp << "plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \\\n"
        "     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \\\n"
        "     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' "
        "title 'Pareto front'\n";
  return gp.str();
}

std::string findGnuplot() {
  if (const char* forced = std::getenv("TESSERA_GNUPLOT"))
    return access(forced, X_OK) == 0 ? std::string(forced) : std::string();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    std::string candidate = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

std::string drawTradeoffPlot(const std::filesystem::path& dir, const TradeoffResult& result) {
  writeText(dir / "tradeoff.gp", tradeoffGnuplotScript(result, "tradeoff.png"));
  std::string gnuplot = findGnuplot();
  if (gnuplot.empty())
    return "gnuplot was not found on PATH (Debian package gnuplot-nox); the plot script is "
           "tradeoff.gp";
  std::string log = (dir / "gnuplot.log").string();
  std::string workDir = dir.string();
  pid_t pid = fork();
  if (pid < 0) return fmt::format("fork: {}", std::strerror(errno));
  if (pid == 0) {
    int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    if (chdir(workDir.c_str()) != 0) _exit(126);
    execl(gnuplot.c_str(), gnuplot.c_str(), "tradeoff.gp", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return fmt::format("{} failed (exit status {}); see {}", gnuplot,
                       WIFEXITED(status) ? WEXITSTATUS(status) : -1, log);
  return {};
}

}  // namespace tessera::node
