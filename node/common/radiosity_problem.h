#pragma once
// A frame's radiosity solve as the farm runs it: the renderer's radiosity input for the frame
// (static triangles, point lights), the settings, the solution key and the patch mesh. The
// master builds it to choose shooters and merge rounds, each worker rebuilds it from the same
// scene to shoot; equal keys prove both have the same problem.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity_bridge.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct RadiosityProblem {
  radiosity::RadiositySettings settings;
  RadiosityInput input;
  uint64_t key = 0;
  int movingObjects = 0;  // moving within the shutter: left out of the solve and traced
  std::shared_ptr<const radiosity::PatchMesh> mesh;  // null until meshed
};

// The problem of `frame`, or nullopt when the frame's plan uses no progressive radiosity solve
// (another integrator, Gauss-Seidel, which workers solve alone, or no triangle or nothing to
// shoot from, whose zero solution the renderer makes itself).
// Without `withMesh` only the key is computed (cheap: for grouping a sequence's frames).
std::optional<RadiosityProblem> farmRadiosityProblem(const v1::Scene& scene,
                                                     const std::filesystem::path& assetRoot,
                                                     int frame, bool withMesh);

// `frames` (in render order) grouped by the solve they share, each group in that order, with a
// line for the plan saying what is done and why.
struct RadiosityFrameGroups {
  std::vector<std::vector<int>> solves;
  std::vector<uint64_t> keys;
  std::string note;
};
RadiosityFrameGroups groupRadiosityFrames(const v1::Scene& scene,
                                          const std::filesystem::path& assetRoot,
                                          const std::vector<int>& frames);

}  // namespace tessera::node
