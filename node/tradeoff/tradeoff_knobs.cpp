#include "node/tradeoff/tradeoff_knobs.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "node/tradeoff/quality_presets.h"

namespace tessera::node {
namespace {

[[noreturn]] void badValue(const std::string& knob, const std::string& value,
                           const std::string& expected) {
  throw std::invalid_argument(
      fmt::format("--knob {}: bad value '{}' (expected {})", knob, value, expected));
}

uint32_t parseCount(const std::string& knob, const std::string& value, uint32_t lo, uint32_t hi) {
  uint32_t n = 0;
  auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || end != value.data() + value.size() || n < lo || n > hi)
    badValue(knob, value, fmt::format("an integer in [{}, {}]", lo, hi));
  return n;
}

// `lo` is excluded when `openLow`, `hi` when `openHigh`.
double parseReal(const std::string& knob, const std::string& value, double lo, double hi,
                 bool openLow, bool openHigh) {
  double x = 0;
  auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
  bool inRange = std::isfinite(x) && (openLow ? x > lo : x >= lo) && (openHigh ? x < hi : x <= hi);
  if (ec != std::errc() || end != value.data() + value.size() || !inRange)
    badValue(knob, value,
             fmt::format("a number in {}{}, {}{}", openLow ? "(" : "[", lo,
                         std::isinf(hi) ? "inf" : fmt::format("{}", hi), openHigh ? ")" : "]"));
  return x;
}

const std::map<std::string, v1::Integrator>& integratorsByName() {
  static const std::map<std::string, v1::Integrator> kinds = {
      {"auto", v1::INTEGRATOR_AUTO},
      {"distributed", v1::INTEGRATOR_DISTRIBUTED},
      {"path", v1::INTEGRATOR_PATH},
      {"radiosity", v1::INTEGRATOR_RADIOSITY},
      {"hybrid", v1::INTEGRATOR_HYBRID}};
  return kinds;
}

}  // namespace

const std::vector<std::string>& tradeoffKnobNames() {
  static const std::vector<std::string> names = {
      "spp",        "adaptive-threshold", "light-zones",         "max-depth",
      "patch-size", "shooting-threshold", "hemicube-resolution", "integrator",
      "quality"};
  return names;
}

void applyKnob(const std::string& name, const std::string& value, v1::Scene& scene) {
  auto* r = scene.mutable_render();
  constexpr double kInf = HUGE_VAL;
  if (name == "spp") {
    r->set_samples_per_pixel(parseCount(name, value, 1, 1u << 20));
  } else if (name == "adaptive-threshold") {
    r->set_adaptive_threshold(parseReal(name, value, 0, kInf, false, true));
  } else if (name == "light-zones") {
    uint32_t zones = parseCount(name, value, 1, 4096);
    r->set_light_zones(zones);
    for (auto& light : *scene.mutable_lights())
      if (light.zones() != 0) light.set_zones(zones);
  } else if (name == "max-depth") {
    r->set_max_depth(parseCount(name, value, 1, 1024));
  } else if (name == "patch-size") {
    r->mutable_radiosity()->set_patch_size(parseReal(name, value, 0, kInf, true, true));
  } else if (name == "shooting-threshold") {
    r->mutable_radiosity()->set_shooting_threshold(parseReal(name, value, 0, 1, true, true));
  } else if (name == "hemicube-resolution") {
    uint32_t n = parseCount(name, value, 2, 8192);
    if (n % 2 != 0) badValue(name, value, "an even integer in [2, 8192]");
    r->mutable_radiosity()->set_hemicube_resolution(n);
  } else if (name == "integrator") {
    auto it = integratorsByName().find(value);
    if (it == integratorsByName().end())
      badValue(name, value, "distributed, path, radiosity, hybrid or auto");
    r->set_integrator(it->second);
  } else if (name == "quality") {
    const auto& names = qualityPresetNames();
    if (std::find(names.begin(), names.end(), value) == names.end())
      badValue(name, value, fmt::format("one of {}", fmt::join(names, ", ")));
    applyQualityPreset(qualityPreset(value), scene);
  } else {
    throw std::invalid_argument(fmt::format("--knob {}: unknown knob (expected one of {})", name,
                                            fmt::join(tradeoffKnobNames(), ", ")));
  }
}

Knob parseKnob(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("--knob '{}': expected NAME=v1,v2,... (knobs: {})",
                                            text, fmt::join(tradeoffKnobNames(), ", ")));
  Knob knob;
  knob.name = text.substr(0, eq);
  const auto& names = tradeoffKnobNames();
  if (std::find(names.begin(), names.end(), knob.name) == names.end())
    throw std::invalid_argument(fmt::format("--knob {}: unknown knob (expected one of {})",
                                            knob.name, fmt::join(names, ", ")));
  std::string list = text.substr(eq + 1);
  size_t start = 0;
  while (true) {
    size_t comma = list.find(',', start);
    std::string value =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (value.empty())
      throw std::invalid_argument(
          fmt::format("--knob {}: empty value in '{}' (expected v1,v2,...)", knob.name, list));
    v1::Scene probe;  // checks the value's range now, before any rendering
    applyKnob(knob.name, value, probe);
    knob.values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return knob;
}

std::vector<LadderPoint> ladderPoints(const std::vector<Knob>& knobs, size_t maxPoints) {
  std::set<std::string> seen;
  size_t count = 1;
  for (const auto& k : knobs) {
    if (!seen.insert(k.name).second)
      throw std::invalid_argument(
          fmt::format("--knob {}: given twice (list all its values in one --knob)", k.name));
    count *= k.values.size();
    if (count > maxPoints)
      throw std::invalid_argument(fmt::format(
          "--knob: the ladder would have more than {} points; give fewer values", maxPoints));
  }
  std::vector<LadderPoint> points(1);
  for (const auto& k : knobs) {
    std::vector<LadderPoint> next;
    for (const auto& p : points)
      for (const auto& v : k.values) {
        next.push_back(p);
        next.back().push_back(v);
      }
    points = std::move(next);
  }
  return points;
}

}  // namespace tessera::node
