#pragma once
// A frame's radiosity solve as the farm runs it. The master keys and groups solves from the
// scene description and the content hashes of its assets alone (it never builds a frame for
// that); one worker prepares each solve (the patch mesh and the point lights' irradiance, as
// radiosity::PreparedSolve bytes) and every shooter rebuilds the same problem from the same
// scene; equal solution keys prove they all have the same one.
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

// The renderer's radiosity input for the frame (static triangles, point lights), the settings,
// the solution key and the patch mesh.
struct RadiosityProblem {
  radiosity::RadiositySettings settings;
  RadiosityInput input;
  uint64_t key = 0;
  int movingObjects = 0;  // moving within the shutter: left out of the solve and traced
  std::shared_ptr<const radiosity::PatchMesh> mesh;  // null until meshed
};

// The problem of `frame`, or nullopt when the frame's plan uses no progressive radiosity solve
// (another integrator, Gauss-Seidel, which workers solve alone, or no triangle or nothing to
// shoot from, whose zero solution the renderer makes itself). Builds the frame.
std::optional<RadiosityProblem> farmRadiosityProblem(const v1::Scene& scene,
                                                     const std::filesystem::path& assetRoot,
                                                     int frame, bool withMesh);

// A worker's answer to a radiosity setup task: radiosity::PreparedSolve bytes for `frame`
// (`needed` false when farmRadiosityProblem finds no solve).
std::string prepareFarmSolve(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                             int frame);

// From the scene description alone: false when no frame of the scene can take a progressive
// solve on the farm (another integrator or solver, or nothing that radiosity meshes); true means
// a setup task finds out.
bool mayTakeFarmSolve(const v1::Scene& scene);

struct AssetHash {
  std::string path;  // as the scene names it
  std::string contentHash;
};

// Hex SHA-256 of everything of `frame` that its radiosity input depends on: the scene without
// camera and timeline, each object's placement at the frame (left out when it moves within the
// shutter) and the assets' content hashes. Equal keys give equal solves.
std::string farmSolveKey(const v1::Scene& scene, const std::vector<AssetHash>& assets, int frame);

// `frames` (in render order) grouped by farm solve key, each group in that order, with a line
// for the plan saying what is done and why. Empty when !mayTakeFarmSolve(scene).
struct RadiosityFrameGroups {
  std::vector<std::vector<int>> solves;
  std::vector<std::string> keys;
  std::string note;
};
RadiosityFrameGroups groupRadiosityFrames(const v1::Scene& scene,
                                          const std::vector<AssetHash>& assets,
                                          const std::vector<int>& frames);

}  // namespace tessera::node
