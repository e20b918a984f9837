#include "renderer/integrator.h"

#include <algorithm>

#include "renderer/radiosity_view.h"
#include "renderer/tile_renderer.h"

namespace tessera {
namespace {
// Up to this many lights each get a shadow ray at every hit; beyond it one is chosen by power.
constexpr size_t kAllLightsLimit = 8;
}  // namespace

Color directLight(const PreparedFrame& frame, const SurfaceHit& hit, const Bsdf& bsdf,
                  const Vec3& wo, float time, PixelSampler& sampler, RenderStats* stats) {
  const auto& lights = frame.lights();
  if (lights.empty()) return Color(0, 0, 0);
  Color sum(0, 0, 0);
  auto shade = [&](const Light& light, float scale) {
    float uZone = sampler.next1D();
    Vec2 u = sampler.next2D();
    auto ls = light.sample(hit.p, hit.frontFace ? hit.ns : -hit.ns, uZone, u);
    if (!ls) return;
    Color f = bsdf.evalNee(wo, ls->wi);
    if (isBlack(f)) return;
    if (stats) stats->shadowRays.fetch_add(1, std::memory_order_relaxed);
    if (frame.occluded(hit.p, hit.ng, ls->wi, ls->distance, time)) return;
    sum += f * ls->contribution * scale;
  };
  if (lights.size() <= kAllLightsLimit) {
    for (const auto& l : lights) shade(*l, 1.0f);
  } else {
    const auto& cdf = frame.lightPowerCdf();
    float total = cdf.back();
    if (!(total > 0)) return sum;
    float u = sampler.next1D() * total;
    size_t i = std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin();
    i = std::min(i, lights.size() - 1);
    float prob = (cdf[i] - (i ? cdf[i - 1] : 0.0f)) / total;
    if (prob > 0) shade(*lights[i], 1.0f / prob);
  }
  return sum;
}

Color estimateRadiance(const PreparedFrame& frame, const Ray& cameraRay, PixelSampler& sampler,
                       RenderStats* stats, PrimaryInfo* primary) {
  const IntegratorKind kind = frame.plan().integrator;
  const uint32_t maxDepth = frame.settings().maxDepth;
  const bool diffuseBounces = kind == IntegratorKind::kPath;
  const LobeSet lobes = diffuseBounces ? LobeSet::kAll : LobeSet::kNonDiffuse;
  const RadiositySolutionView* radiosity = frame.radiosity();
  Color L(0, 0, 0);
  Color throughput(1, 1, 1);
  bool countEmission = true;  // camera rays and specular bounces see emitters directly
  Ray ray = cameraRay;
  for (uint32_t depth = 0;; ++depth) {
    auto hit = frame.intersect(ray);
    if (!hit) {
      L += throughput * frame.background(ray.direction);
      break;
    }
    const Material& m = *hit->material;
    if (depth == 0 && primary) {
      primary->hit = true;
      primary->depth = hit->t;
      primary->normal = hit->ns;
      primary->albedo = m.hasDiffuse() ? m.diffuse : m.specular;
    }
    if (kind == IntegratorKind::kRadiosity) {
      // The solution's B / pi already includes the emission of surfaces in the solution.
      if (radiosity) L += throughput * radiosity->radiance(*hit);
      break;
    }
    if ((countEmission || !hit->emitterSampled) && m.isEmissive() &&
        (hit->frontFace || m.twoSided))
      L += throughput * m.emission;
    if (depth >= maxDepth) break;
    Bsdf bsdf(m, hit->ns, hit->ng, hit->frontFace);
    Vec3 wo = -ray.direction;
    if (bsdf.hasNeeLobes())
      L += throughput * directLight(frame, *hit, bsdf, wo, ray.time, sampler, stats);
    if (kind == IntegratorKind::kHybrid && radiosity && m.hasDiffuse())
      L += throughput * m.diffuse * radiosity->indirectIrradiance(*hit) * kInvPi;
    float uLobe = sampler.next1D();
    Vec2 u = sampler.next2D();
    auto s = bsdf.sample(wo, uLobe, u, lobes);
    if (!s) break;
    throughput *= s->weight;
    if (isBlack(throughput) || !isFinite(throughput)) break;
    countEmission = s->specular;
    if (diffuseBounces && depth >= 3) {
      // Russian roulette keeps long paths unbiased at bounded cost.
      float q = std::min(0.95f, maxComponent(throughput));
      if (sampler.next1D() >= q) break;
      throughput /= q;
    }
    ray = frame.spawnRay(*hit, s->wi, ray.time);
    if (stats) stats->bounceRays.fetch_add(1, std::memory_order_relaxed);
  }
  return L;
}

}  // namespace tessera
