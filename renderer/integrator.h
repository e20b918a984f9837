#pragma once
// Radiance along a camera ray. One loop serves the three ray-tracing integrators:
// - distributed (Cook): direct light from every light at each hit, recursion only through
//   specular, glossy and transmission lobes;
// - path: the same plus diffuse bounces with Russian roulette: unbiased, the reference;
// - hybrid: distributed plus the radiosity solution's indirect diffuse light.
#include "renderer/prepared_frame.h"
#include "renderer/sampler.h"

namespace tessera {

struct RenderStats;

// What the first hit of a camera ray says, for the auxiliary output channels.
struct PrimaryInfo {
  bool hit = false;
  float depth = 0;
  Vec3 normal{0, 0, 0};
  Color albedo{0, 0, 0};
};

Color estimateRadiance(const PreparedFrame& frame, const Ray& cameraRay, PixelSampler& sampler,
                       RenderStats* stats, PrimaryInfo* primary);

// Direct light at a hit from the frame's lights (all of them when there are few, one chosen
// by power otherwise), with shadow rays.
Color directLight(const PreparedFrame& frame, const SurfaceHit& hit, const class Bsdf& bsdf,
                  const Vec3& wo, float time, PixelSampler& sampler, RenderStats* stats);

}  // namespace tessera
