#pragma once
// The knobs of a radiosity solve (mirrors tessera.v1.RadiositySettings in scene.proto; the
// renderer converts one into the other). Every field takes part in the solution's key.
#include <cstddef>
#include <cstdint>
#include <string>

namespace tessera::radiosity {

enum class FormFactorMethod : uint8_t {
  kHemicube = 0,  // Cohen-Greenberg 1985, one Embree ray per hemicube pixel
  kRayCast = 1,   // Wallace, Elmquist, Haines 1989, receiver-to-source occlusion rays
};

enum class RadiositySolver : uint8_t {
  kProgressive = 0,  // shooting, no matrix stored (Cohen, Chen, Wallace, Greenberg 1988)
  kGaussSeidel = 1,  // full matrix, gathering iterations
};

struct RadiositySettings {
  // Longest patch edge in scene units; 0 picks 1/16 of the scene's bounding-box diagonal.
  double patchSize = 0.0;
  FormFactorMethod method = FormFactorMethod::kHemicube;
  // Pixels along the top face of the hemicube (the side faces are half as tall). Even, >= 2.
  int hemicubeResolution = 128;
  // Hemicubes per shooter along each side of its sub-triangle grid (origins^2 hemicubes of
  // resolution / origins pixels each: same rays, area-integrated shooter). 1 is the classic
  // single hemicube at the patch centre; 4 (16 hemicubes of 32 pixels at the default resolution)
  // brings the furnace's worst patch from 10% to about 1%.
  int hemicubeOrigins = 4;
  // Ray-cast: sample points per source patch (rounded down to a square number, >= 1).
  int raySamples = 16;
  RadiositySolver solver = RadiositySolver::kProgressive;
  // Progressive, hemicube: shooters are groups of shooterGroup x shooterGroup cells of each
  // triangle's patch grid (shooter_groups.h; emitters alone), receivers the patches. A power of
  // two in [1, 16]; 1 shoots from every patch.
  int shooterGroup = 1;
  // Progressive: stop when the unshot power is below this fraction of the emitted power.
  double shootingThreshold = 0.01;
  // Progressive: cap on shots (a round of k shooters counts k).
  int64_t maxShots = 200000;
  // Progressive: shooters per round, computed independently and summed exactly (a farm splits
  // a round into shooter tasks). 0 picks it from the patch count (shootersPerRound()).
  int shootersPerRound = 0;
  // Gauss-Seidel: stop when the largest change of any B is below tolerance * (largest E).
  double tolerance = 1e-5;
  // Gauss-Seidel: cap on sweeps.
  int maxIterations = 2000;
  // Form-factor rows are kept while they fit in this many bytes (then recomputed per shot).
  // Not part of the key: rows are rounded to float either way, so results do not change.
  size_t rowCacheBytes = size_t{256} << 20;
  // Gauss-Seidel refuses more patches than this (it stores the full N x N matrix).
  int maxMatrixPatches = 8192;
  // Meshing refuses to produce more patches than this.
  int64_t maxPatches = int64_t{1} << 21;
};

// The shooters of each round for a mesh of `patches` shooters (patches or shooter groups): the
// setting, or when it is 0 about 1 in 32 of them, within [16, 1024]. Each round costs a pass over
// every patch (choosing, merging, applying) and, on a farm, a round trip to the master; shooting 3%
// of the patches at once costs about 3% more shots than one at a time (4,064 patches of the Cornell
// box: 11,040 shots at 128 per round against 10,752 at 16) and makes rounds large enough to keep
// workers busy.
int shootersPerRound(const RadiositySettings& settings, size_t patches);

// Throws RadiosityError naming the first field out of range.
void validate(const RadiositySettings& settings);

std::string toString(FormFactorMethod method);
std::string toString(RadiositySolver solver);

}  // namespace tessera::radiosity
