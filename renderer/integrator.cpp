#include "renderer/integrator.h"

#include <algorithm>

#include "renderer/radiosity_view.h"
#include "renderer/render_stats.h"
#include "renderer/surface_shading.h"

namespace tessera {
namespace {
// Up to this many lights each get a shadow ray at every hit; beyond it one is chosen by power.
constexpr size_t kAllLightsLimit = 8;

// How directLight picks the lights that get a shadow ray at a point.
enum class LightPick {
  kEvery,       // each light gets its own ray (probability 1)
  kByEstimate,  // the path tracer: one light, by its estimated contribution here
  kByPower,     // more lights than kAllLightsLimit: one light, by the power CDF
};

LightPick lightPickOf(const PreparedFrame& frame) {
  const size_t count = frame.lights().size();
  if (count == 1 || (count <= kAllLightsLimit && frame.plan().integrator != IntegratorKind::kPath))
    return LightPick::kEvery;
  return count <= kAllLightsLimit ? LightPick::kByEstimate : LightPick::kByPower;
}

// The path tracer's weights of choosing each light at `p`: its estimated contribution, with a
// floor of a tenth of the mean so that every light stays reachable (unbiased). Returns the sum.
float estimateWeights(const PreparedFrame& frame, const Vec3& p, const Vec3& n, float* weights) {
  const auto& lights = frame.lights();
  float total = 0;
  for (size_t i = 0; i < lights.size(); ++i) {
    weights[i] = lights[i]->estimate(p, n);
    total += weights[i];
  }
  const float floorW = total > 0 ? 0.1f * total / lights.size() : 1.0f;
  total = 0;
  for (size_t i = 0; i < lights.size(); ++i) total += (weights[i] += floorW);
  return total;
}

// The probability of picking light `index` by the frame's power CDF (0 when nothing emits).
float powerPickProbability(const PreparedFrame& frame, size_t index) {
  const auto& cdf = frame.lightPowerCdf();
  const float total = cdf.back();
  if (!(total > 0)) return 0.0f;
  return (cdf[index] - (index ? cdf[index - 1] : 0.0f)) / total;
}

// The probability that directLight at `p` (normal `n`) sends a shadow ray to light `index`.
float lightPickProbability(const PreparedFrame& frame, const Vec3& p, const Vec3& n, size_t index) {
  switch (lightPickOf(frame)) {
    case LightPick::kEvery:
      return 1.0f;
    case LightPick::kByEstimate: {
      float weights[kAllLightsLimit];
      const float total = estimateWeights(frame, p, n, weights);
      return weights[index] / total;
    }
    case LightPick::kByPower:
      return powerPickProbability(frame, index);
  }
  return 0.0f;
}

// Whether the shadow ray from `hit` reaches the light sample's point. The ray leaves from the
// offset origin towards the point itself, so that it meets the light's surface where the point
// is, less the far end's offset: aimed along the direction from the unoffset hit it would meet
// the surface earlier by the origin's offset over the cosine there, which at grazing angles
// (a sphere light's rim) exceeds the far end's offset and hid the light from its own sample
// while BSDF-sampled rays still found it.
bool lightVisible(const PreparedFrame& frame, const SurfaceHit& hit, const LightSample& ls,
                  float time) {
  const float side = ls.wi.dot(hit.ng) >= 0 ? 1.0f : -1.0f;
  const float originOffset = frame.offsetFor(hit.p);
  const Vec3 d = ls.point - (hit.p + hit.ng * (side * originOffset));
  const float length = d.length();
  if (!(length > 0)) return true;
  // occluded() offsets the origin again (the same way) and shortens the far end by both
  // offsets: adding the origin's back leaves the far end's alone.
  return !frame.occluded(hit.p, hit.ng, d / length, length + originOffset, time);
}

// The normal directLight gives the lights at a hit (for zone and light choice).
Vec3 lightingNormal(const SurfaceHit& hit) {
  return hit.frontFace ? hit.ns : -hit.ns;
}
}  // namespace

Color directLight(const PreparedFrame& frame, const SurfaceHit& hit, const Bsdf& bsdf,
                  const Vec3& wo, float time, LobeSet lobes, EmitterStrategies strategies,
                  PixelSampler& sampler, RenderStats* stats) {
  const auto& lights = frame.lights();
  if (lights.empty()) return Color(0, 0, 0);
  const Vec3 n = lightingNormal(hit);
  const bool mis = strategies == EmitterStrategies::kMultipleImportance;
  Color sum(0, 0, 0);
  // `probability` that this light was picked, `scale` its reciprocal as the pick computed it.
  auto shade = [&](const Light& light, float probability, float scale) {
    float uZone = sampler.next1D();
    Vec2 u = sampler.next2D();
    auto ls = light.sample(hit.p, n, uZone, u);
    if (!ls) return;
    Color f;
    if (mis && light.foundByRays() && ls->pdf > 0) {
      // BSDF sampling finds this light too: the power heuristic shares the lobes it samples.
      const float w = powerHeuristic(probability * ls->pdf, bsdf.pdf(wo, ls->wi, lobes));
      if (lobes == LobeSet::kAll) {
        f = bsdf.evalNee(wo, ls->wi) * w;
      } else {
        // Nothing else finds the diffuse lobe's light when diffuse bounces are not traced.
        NeeValue parts = bsdf.evalNeeParts(wo, ls->wi);
        f = parts.diffuse + parts.glossy * w;
      }
    } else {
      f = bsdf.evalNee(wo, ls->wi);
    }
    if (isBlack(f)) return;
    if (stats) stats->shadowRays.fetch_add(1, std::memory_order_relaxed);
    if (!lightVisible(frame, hit, *ls, time)) return;
    sum += f * ls->contribution * scale;
  };
  switch (lightPickOf(frame)) {
    case LightPick::kEvery:
      for (const auto& l : lights) shade(*l, 1.0f, 1.0f);
      break;
    case LightPick::kByEstimate: {
      // The path tracer sends one shadow ray per bounce; Cook's integrators give every light
      // its own ray.
      float weights[kAllLightsLimit];
      const float total = estimateWeights(frame, hit.p, n, weights);
      float u = sampler.next1D() * total;
      size_t i = 0;
      for (; i + 1 < lights.size() && u >= weights[i]; ++i) u -= weights[i];
      shade(*lights[i], weights[i] / total, total / weights[i]);
      break;
    }
    case LightPick::kByPower: {
      const auto& cdf = frame.lightPowerCdf();
      float total = cdf.back();
      if (!(total > 0)) break;
      float u = sampler.next1D() * total;
      size_t i = std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin();
      i = std::min(i, lights.size() - 1);
      const float prob = powerPickProbability(frame, i);
      if (prob > 0) shade(*lights[i], prob, 1.0f / prob);
      break;
    }
  }
  return sum;
}

float emitterHitWeight(const PreparedFrame& frame, const SurfaceHit& from,
                       const SurfaceHit& emitter, float bsdfPdf) {
  const int index = frame.build().lights.lightAt(emitter.object, emitter.primitive);
  if (index < 0) return 0.0f;
  const Vec3 n = lightingNormal(from);
  const float lightPdf = lightPickProbability(frame, from.p, n, index) *
                         frame.lights()[index]->pdf(from.p, n, emitter.p);
  return powerHeuristic(bsdfPdf, lightPdf);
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
                       const std::optional<textures::RayDifferential>& cameraDifferential,
                       EmitterStrategies strategies) {
  return estimateRadiance(frame, cameraRay, frame.intersect(cameraRay), sampler, stats, primary,
                          cameraDifferential, strategies);
}

Color estimateRadiance(const PreparedFrame& frame, const Ray& cameraRay,
                       const std::optional<SurfaceHit>& cameraHit, PixelSampler& sampler,
                       RenderStats* stats, PrimaryInfo* primary,
                       const std::optional<textures::RayDifferential>& cameraDifferential,
                       EmitterStrategies strategies) {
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
  const bool mis = strategies == EmitterStrategies::kMultipleImportance;
  bool countEmission = true;  // camera rays and specular bounces see emitters directly
  float lastPdf = 0;          // density of the last non-specular BSDF sample (for MIS)
  SurfaceHit lastHit;         // where that sample was drawn (for the lights' densities)
  std::optional<textures::RayDifferential> diff = cameraDifferential;
  Ray ray = cameraRay;
  for (uint32_t depth = 0;; ++depth) {
    // A copy of the camera ray's hit (trivially copyable), not a default-constructed optional:
    // GCC clears the whole of that.
    const std::optional<SurfaceHit> hit = depth == 0 ? cameraHit : frame.intersect(ray);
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
    if (m.isEmissive() && (hit->frontFace || m.twoSided)) {
      if (countEmission || !hit->emitterSampled)
        L += throughput * m.emission;
      else if (mis)
        // A non-specular bounce found a light that the last hit also sampled.
        L += throughput * m.emission * emitterHitWeight(frame, lastHit, *hit, lastPdf);
    }
    if (depth >= maxDepth) break;
    Bsdf bsdf(m, textured ? shading.shadingNormal : hit->ns, hit->ng, hit->frontFace, textured);
    Vec3 wo = -ray.direction;
    const bool gathering = gatherBounces > 0;
    const LobeSet lobesHere = gathering ? LobeSet::kAll : lobes;
    if (bsdf.hasNeeLobes()) {
      L += throughput *
           directLight(frame, *hit, bsdf, wo, ray.time, lobesHere, strategies, sampler, stats);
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
    lastHit = *hit;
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
