#pragma once
// The quality knobs `tessera tradeoff` can sweep, parsed from `--knob NAME=v1,v2,...`, and the
// ladder of settings they span (every combination, first knob varying slowest).
#include <string>
#include <vector>

#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct Knob {
  std::string name;                 // one of tradeoffKnobNames()
  std::vector<std::string> values;  // as given, each checked for the knob's range
};

// spp, adaptive-threshold, light-zones, max-depth, patch-size, shooting-threshold,
// hemicube-resolution, integrator, and quality (a whole preset: give it first so that the knobs
// after it override its fields, as explicit flags do).
const std::vector<std::string>& tradeoffKnobNames();

// Parses "NAME=v1,v2,..."; throws std::invalid_argument naming the knob and the bad value.
Knob parseKnob(const std::string& text);

// One point of the ladder: a value for every knob, in the order the knobs were given.
using LadderPoint = std::vector<std::string>;

// The Cartesian product of the knobs' values. Throws std::invalid_argument when a knob is given
// twice or the ladder has more than `maxPoints` points.
std::vector<LadderPoint> ladderPoints(const std::vector<Knob>& knobs, size_t maxPoints = 256);

// Sets one knob on the scene. light-zones also replaces the zone count of every area light that
// has its own, so the knob acts on every light.
void applyKnob(const std::string& name, const std::string& value, v1::Scene& scene);

}  // namespace tessera::node
