#pragma once
// The flags shared by `tessera render`, `plan` and `tradeoff`: they override the scene file.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct RenderOverrides {
  std::string quality;  // a preset of node/quality_presets.h, applied before the flags below
  std::optional<uint32_t> spp;
  std::string integrator;  // distributed | path | radiosity | hybrid | auto
  std::optional<uint32_t> maxDepth;
  std::string resolution;  // WxH
  std::optional<uint64_t> seed;
  std::optional<uint32_t> tileSize;
  std::string lookFrom, lookAt, up;  // X,Y,Z
  std::optional<double> fov;
};

void addRenderOverrideFlags(CLI::App& cmd, RenderOverrides& o);

// Applies the quality preset (if any), then the explicit flags; throws std::invalid_argument naming
// the flag on bad values.
void applyOverrides(const RenderOverrides& o, v1::Scene& scene);

}  // namespace tessera::node
