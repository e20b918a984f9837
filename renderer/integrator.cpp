#include "renderer/integrator.h"

#include <algorithm>

#include "renderer/radiosity_view.h"
#include "renderer/render_stats.h"
#include "renderer/surface_shading.h"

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
  if (lights.size() == 1 ||
      (lights.size() <= kAllLightsLimit && frame.plan().integrator != IntegratorKind::kPath)) {
    for (const auto& l : lights) shade(*l, 1.0f);
  } else if (lights.size() <= kAllLightsLimit) {
    // The path tracer sends one shadow ray per bounce, to a light chosen in proportion to its
    // estimated contribution here, with a floor of a tenth of the mean so that every light
    // stays reachable (unbiased). Cook's integrators above give every light its own ray.
    float weights[kAllLightsLimit];
    float total = 0;
    for (size_t i = 0; i < lights.size(); ++i) {
      weights[i] = lights[i]->estimate(hit.p, hit.frontFace ? hit.ns : -hit.ns);
      total += weights[i];
    }
    const float floorW = total > 0 ? 0.1f * total / lights.size() : 1.0f;
    total = 0;
    for (size_t i = 0; i < lights.size(); ++i) total += (weights[i] += floorW);
    float u = sampler.next1D() * total;
    size_t i = 0;
    for (; i + 1 < lights.size() && u >= weights[i]; ++i) u -= weights[i];
    shade(*lights[i], total / weights[i]);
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

Color environmentLight(const PreparedFrame& frame, const SurfaceHit& hit, const Bsdf& bsdf,
                       const Vec3& wo, float time, LobeSet lobes, PixelSampler& sampler,
                       RenderStats* stats) {
  const textures::Environment* env = frame.environmentLight();
  Vec2 u = sampler.next2D();
  if (!env) return Color(0, 0, 0);
  textures::EnvironmentSample es = env->sample(u.x, u.y);
  if (!(es.pdf > 0) || isBlack(es.radiance)) return Color(0, 0, 0);
  NeeValue f = bsdf.evalNeeParts(wo, es.direction);
  if (isBlack(f.diffuse) && isBlack(f.glossy)) return Color(0, 0, 0);
  if (stats) stats->shadowRays.fetch_add(1, std::memory_order_relaxed);
  if (!frame.escapes(hit.p, hit.ng, es.direction, time)) return Color(0, 0, 0);
  const float wBsdf = powerHeuristic(es.pdf, bsdf.pdf(wo, es.direction, lobes));
  // Without diffuse bounces nothing else finds the diffuse lobe's env light.
  const float wDiffuse = lobes == LobeSet::kAll ? wBsdf : 1.0f;
  return (f.diffuse * wDiffuse + f.glossy * wBsdf) * es.radiance / es.pdf;
}

namespace {
// Carries a ray's differentials through a specular bounce; empty when they cannot follow.
std::optional<textures::RayDifferential> bounceDifferential(const PreparedFrame& frame,
                                                            const SurfaceHit& hit, const Ray& ray,
                                                            const textures::RayDifferential& diff,
                                                            const BsdfSample& s) {
  auto surface = textures::transferToSurface(diff, ray.direction, hit.t, hit.ng);
  if (!surface) return std::nullopt;
  Vec3 n = hit.frontFace ? hit.ns : -hit.ns;  // faces the incoming ray
  Vec3 dNdx(0, 0, 0), dNdy(0, 0, 0);
  const auto& o = frame.objects()[hit.object];
  if (o.kind == SceneObject::Kind::kSphere && o.radius > 0) {
    // A sphere's normal turns with the point: dN = (dP - n (n.dP)) / r.
    dNdx = (surface->dPdx - n * n.dot(surface->dPdx)) / o.radius;
    dNdy = (surface->dPdy - n * n.dot(surface->dPdy)) / o.radius;
    if (!hit.frontFace) {
      // Seen from inside, the normal facing the ray is the inward one: it turns the other way.
      dNdx = -dNdx;
      dNdy = -dNdy;
    }
  }
  if (!s.transmitted)
    return textures::reflectDifferential(diff, ray.direction, n, *surface, dNdx, dNdy);
  const float eta = hit.frontFace ? 1.0f / hit.material->ior : hit.material->ior;
  return textures::refractDifferential(diff, ray.direction, n, eta, *surface, dNdx, dNdy);
}
}  // namespace

Color estimateRadiance(const PreparedFrame& frame, const Ray& cameraRay, PixelSampler& sampler,
                       RenderStats* stats, PrimaryInfo* primary,
                       const std::optional<textures::RayDifferential>& cameraDifferential) {
  const IntegratorKind kind = frame.plan().integrator;
  const uint32_t maxDepth = frame.settings().maxDepth;
  const bool diffuseBounces = kind == IntegratorKind::kPath;
  const LobeSet lobes = diffuseBounces ? LobeSet::kAll : LobeSet::kNonDiffuse;
  const RadiositySolutionView* radiosity = frame.radiosity();
  const bool hybrid = kind == IntegratorKind::kHybrid && radiosity;
  // The gathering hybrid traces this many diffuse bounces before it reads the radiosity
  // solution: the patches' error is then averaged over the hemisphere of the first diffuse hit
  // instead of showing in it (a final gather).
  uint32_t gatherBounces = hybrid ? frame.plan().gatherBounces : 0;
  const bool envLight = frame.environmentLight() != nullptr;
  Color L(0, 0, 0);
  Color throughput(1, 1, 1);
  bool countEmission = true;  // camera rays and specular bounces see emitters directly
  float lastPdf = 0;          // density of the last non-specular BSDF sample (for env MIS)
  std::optional<textures::RayDifferential> diff = cameraDifferential;
  Ray ray = cameraRay;
  for (uint32_t depth = 0;; ++depth) {
    auto hit = frame.intersect(ray);
    if (!hit) {
      Color env = frame.background(ray.direction);
      // After a non-specular bounce the env samples found this direction too.
      if (envLight && !countEmission)
        env *= powerHeuristic(lastPdf, frame.environmentLight()->pdf(ray.direction));
      L += throughput * env;
      break;
    }
    const Material& m = *hit->material;
    SurfaceShading shading;
    const SurfaceShading* textured = nullptr;
    if (m.hasSurfaceDetail()) {
      std::optional<textures::SurfaceDifferential> footprint;
      if (diff) footprint = textures::transferToSurface(*diff, ray.direction, hit->t, hit->ng);
      shading = shadeSurface(frame, *hit, footprint);
      textured = &shading;
    }
    const Color& albedo = textured ? shading.diffuse : m.diffuse;
    if (depth == 0 && primary) {
      primary->hit = true;
      primary->depth = hit->t;
      primary->normal = textured ? shading.shadingNormal : hit->ns;
      primary->albedo = !isBlack(albedo) ? albedo : (textured ? shading.specular : m.specular);
    }
    if (kind == IntegratorKind::kRadiosity) {
      // The solution's B / pi already includes the emission of surfaces in the solution.
      if (radiosity) L += throughput * radiosity->radiance(*hit);
      break;
    }
    if ((countEmission || !hit->emitterSampled) && m.isEmissive() && (hit->frontFace || m.twoSided))
      L += throughput * m.emission;
    if (depth >= maxDepth) break;
    Bsdf bsdf(m, textured ? shading.shadingNormal : hit->ns, hit->ng, hit->frontFace, textured);
    Vec3 wo = -ray.direction;
    const bool gathering = gatherBounces > 0;
    const LobeSet lobesHere = gathering ? LobeSet::kAll : lobes;
    if (bsdf.hasNeeLobes()) {
      L += throughput * directLight(frame, *hit, bsdf, wo, ray.time, sampler, stats);
      if (envLight)
        L += throughput *
             environmentLight(frame, *hit, bsdf, wo, ray.time, lobesHere, sampler, stats);
    }
    // Radiosity's patches carry the mean albedo; the pixel gets the texture's own.
    if (hybrid && !gathering && !isBlack(albedo))
      L += throughput * albedo * radiosity->indirectIrradiance(*hit) * kInvPi;
    float uLobe = sampler.next1D();
    Vec2 u = sampler.next2D();
    auto s = bsdf.sample(wo, uLobe, u, lobesHere);
    if (!s) break;
    throughput *= s->weight;
    if (isBlack(throughput) || !isFinite(throughput)) break;
    countEmission = s->specular;
    lastPdf = s->pdf;
    if (gathering && !s->specular) --gatherBounces;
    if (s->specular && frame.reflectionMapping()) {
      // The seed's fast mode: the mirror or glass direction reads the map, nothing is traced.
      L += throughput * frame.background(s->wi);
      break;
    }
    if (diff) diff = s->specular ? bounceDifferential(frame, *hit, ray, *diff, *s) : std::nullopt;
    if (diffuseBounces && depth >= 3) {
      // Russian roulette keeps long paths unbiased at bounded cost. Paths survive with
      // probability equal to their throughput (when below one), so the surviving throughput is
      // renormalised to one and never grows: reflectivity near 1 gives long paths, not spikes.
      float q = std::min(1.0f, maxComponent(throughput));
      if (q < 1.0f) {
        if (sampler.next1D() >= q) break;
        throughput /= q;
      }
    }
    ray = frame.spawnRay(*hit, s->wi, ray.time);
    if (stats) stats->bounceRays.fetch_add(1, std::memory_order_relaxed);
  }
  return L;
}

}  // namespace tessera
