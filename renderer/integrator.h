#pragma once
// Radiance along a camera ray. One loop serves the three ray-tracing integrators:
// - distributed (Cook): direct light from every light at each hit, recursion only through
//   specular, glossy and transmission lobes;
// - path: the same plus diffuse bounces with Russian roulette: unbiased, the reference;
// - hybrid: distributed plus the radiosity solution's indirect diffuse light.
//
// Environment maps light the scene by next-event estimation (importance-sampled by luminance)
// combined with BSDF sampling by the power heuristic: an env sample and a BSDF-sampled ray that
// escapes are weighted p_a^2 / (p_env^2 + p_bsdf^2). The distributed and hybrid integrators
// never sample the diffuse lobe, so its env light comes from the env samples alone (weight 1);
// delta lobes (mirror, glass) see the environment along their one direction (weight 1).
// A constant environment colour is not sampled: BSDF rays that escape see it.
//
// Area and sphere lights are combined the same way: a light sample is weighted against the
// BSDF's density of its direction, and a non-specular BSDF-sampled ray that hits a light the
// last hit sampled adds the light's emission weighted p_bsdf^2 / (p_bsdf^2 + p_light^2), where
// p_light is the light's density of that direction (Cook's zones: the zone's probability times
// zones / area, in solid angle) times the probability that directLight picked that light. As
// for the environment, the diffuse lobe of a light sample keeps weight 1 when diffuse bounces
// are not traced; point and spot lights, and the triangles of moving meshes (sampled where they
// are at shutter open), are found by light samples only. No sample dimension is added: the
// BSDF-hit weight is computed, not sampled.
#include <optional>

#include "renderer/prepared_frame.h"
#include "renderer/sampler.h"
#include "renderer/textures/ray_differentials.h"

namespace tessera {

struct RenderStats;

// What the first hit of a camera ray says, for the auxiliary output channels.
struct PrimaryInfo {
  bool hit = false;
  float depth = 0;
  Vec3 normal{0, 0, 0};
  Color albedo{0, 0, 0};
};

// How the light of area and sphere lights reaches non-specular lobes: both strategies weighted
// by multiple importance sampling (what renders use), or light samples alone (as before MIS;
// kept for tests and measurements that compare the two).
enum class EmitterStrategies { kMultipleImportance, kLightSamplesOnly };

// `cameraDifferential`, when given, is carried through mirror reflection and refraction to give
// textured materials their filter footprints (none: point-sampled textures).
Color estimateRadiance(const PreparedFrame& frame, const Ray& cameraRay, PixelSampler& sampler,
                       RenderStats* stats, PrimaryInfo* primary,
                       const std::optional<textures::RayDifferential>& cameraDifferential = {},
                       EmitterStrategies strategies = EmitterStrategies::kMultipleImportance);
// The same from a camera ray whose first hit is known already (`cameraHit`, none when the ray
// leaves the scene: frame.intersect(cameraRay), or the same bits from intersectCoherent, which
// traces a pixel's camera rays together).
Color estimateRadiance(const PreparedFrame& frame, const Ray& cameraRay,
                       const std::optional<SurfaceHit>& cameraHit, PixelSampler& sampler,
                       RenderStats* stats, PrimaryInfo* primary,
                       const std::optional<textures::RayDifferential>& cameraDifferential = {},
                       EmitterStrategies strategies = EmitterStrategies::kMultipleImportance);

// Light from the environment at a hit by one importance-sampled direction, MIS-weighted
// against BSDF sampling of `lobes` (see above).
Color environmentLight(const PreparedFrame& frame, const SurfaceHit& hit, const class Bsdf& bsdf,
                       const Vec3& wo, float time, LobeSet lobes, PixelSampler& sampler,
                       RenderStats* stats);

// The power heuristic's weight of a strategy with density `a` against one with density `b`.
inline float powerHeuristic(float a, float b) {
  if (!(a > 0)) return 0.0f;
  if (std::isinf(a)) return 1.0f;
  const float a2 = a * a, b2 = b * b;
  // A light's density grows without bound towards grazing angles: past sqrt(FLT_MAX) the
  // squares overflow (inf / inf), and the ratio form keeps the weight finite.
  if (std::isinf(a2) || std::isinf(b2)) {
    const float r = b / a;
    return 1.0f / (1.0f + r * r);
  }
  return a2 / (a2 + b2);
}

// Direct light at a hit from the frame's lights (all of them when there are few, one chosen
// by power otherwise), with shadow rays; `lobes` are those the BSDF-sampled bounce from this
// hit may choose (the other strategy of the MIS weights).
Color directLight(const PreparedFrame& frame, const SurfaceHit& hit, const class Bsdf& bsdf,
                  const Vec3& wo, float time, LobeSet lobes, EmitterStrategies strategies,
                  PixelSampler& sampler, RenderStats* stats);

// The MIS weight of the emission of `emitter`, a light found by a non-specular BSDF sample of
// density `bsdfPdf` drawn at `from` (where directLight sampled the lights too); 0 when the
// light is not found by rays (its light came from the light samples alone).
float emitterHitWeight(const PreparedFrame& frame, const SurfaceHit& from,
                       const SurfaceHit& emitter, float bsdfPdf);

}  // namespace tessera
