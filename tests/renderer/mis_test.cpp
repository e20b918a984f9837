// Multiple importance sampling of area and sphere lights: the path and distributed integrators
// against quadrature of the light a diffuse, a glossy and a mixed floor reflect from each kind of
// light (rectangle, disk, emissive triangle, emissive quad, sphere; one light, two lights picked
// by estimate, ten picked by power), and the error MIS saves on a glossy floor at equal samples.
#include <gtest/gtest.h>

#include "renderer/integrator.h"
#include "renderer/prepared_frame.h"
#include "tests/renderer/light_quadrature.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

const Vec3 kEye(0, 1, -2);

struct FloorMaterial {
  const char* name;
  double kd, ks, shininess;
};
const FloorMaterial kDiffuse{"diffuse", 0.5, 0, 0};
const FloorMaterial kGlossy{"glossy", 0, 0.8, 60};
const FloorMaterial kMixed{"mixed", 0.3, 0.6, 300};

enum class LightKind { kRect, kDisk, kTriangle, kQuad, kSphere, kTwoRects, kTenRects };
const char* nameOf(LightKind k) {
  switch (k) {
    case LightKind::kRect:
      return "rect";
    case LightKind::kDisk:
      return "disk";
    case LightKind::kTriangle:
      return "emissive triangle";
    case LightKind::kQuad:
      return "emissive quad";
    case LightKind::kSphere:
      return "sphere";
    case LightKind::kTwoRects:
      return "two rects";
    case LightKind::kTenRects:
      return "ten rects";
  }
  return "";
}

// A floor at y = 0 under lights around (0, 2, 4), where the mirror direction from kEye through
// the origin meets the plane y = 2. Radiance 3 (2 for the second of two lights).
v1::Scene floorScene(const FloorMaterial& fm, LightKind kind, v1::Integrator integrator) {
  v1::Scene s;
  setCamera(s, vec(kEye.x, kEye.y, kEye.z), vec(0, 0, 0), 1, 1, 1);
  auto* m = addDiffuse(s, "floor", fm.kd);
  *m->mutable_specular() = rgb(fm.ks, fm.ks, fm.ks);
  m->set_shininess(fm.shininess);
  addQuad(s, "floor", vec(-5, 0, -5), vec(0, 0, 10), vec(10, 0, 0));
  auto* glow = s.add_materials();
  glow->set_name("glow");
  *glow->mutable_emission() = rgb(3, 3, 3);
  auto rect = [&](v1::Vec3 corner, v1::Vec3 e1, v1::Vec3 e2, double L) {
    auto* r = s.add_lights()->mutable_rect();
    *r->mutable_corner() = corner;
    *r->mutable_edge1() = e1;
    *r->mutable_edge2() = e2;
    *r->mutable_radiance() = rgb(L, L, L);
  };
  switch (kind) {
    case LightKind::kRect:
      rect(vec(-1, 2, 3), vec(2, 0, 0), vec(0, 0, 2), 3);
      break;
    case LightKind::kDisk: {
      auto* d = s.add_lights()->mutable_disk();
      *d->mutable_center() = vec(0, 2, 4);
      *d->mutable_normal() = vec(0, -1, 0);
      d->set_radius(1);
      *d->mutable_radiance() = rgb(3, 3, 3);
      break;
    }
    case LightKind::kTriangle: {
      auto* o = s.add_objects();
      o->set_name("triangle");
      o->set_material("glow");
      for (auto v : {vec(-1, 2, 3), vec(1, 2, 3.5), vec(0.2, 2.2, 5)})
        *o->mutable_polygon()->add_vertices() = v;
      break;
    }
    case LightKind::kQuad:
      addQuad(s, "glow", vec(-1, 2, 3), vec(2, 0, 0), vec(0, 0, 2));
      break;
    case LightKind::kSphere: {
      auto* sp = s.add_lights()->mutable_sphere();
      *sp->mutable_center() = vec(0, 2.5, 4);
      sp->set_radius(0.6);
      *sp->mutable_radiance() = rgb(3, 3, 3);
      break;
    }
    case LightKind::kTwoRects:
      rect(vec(-1, 2, 3), vec(2, 0, 0), vec(0, 0, 2), 3);
      rect(vec(-3, 1.5, 0), vec(1, 0, 0), vec(0, 0, 1.5), 2);
      break;
    case LightKind::kTenRects:
      // More than directLight's eight: one light per shadow ray, picked by power.
      for (int i = 0; i < 10; ++i)
        rect(vec(-2.5 + 0.5 * i, 2, 3 + 0.2 * (i % 3)), vec(0.45, 0, 0), vec(0, 0, 1.2 + 0.1 * i),
             1 + 0.3 * i);
      break;
  }
  s.mutable_render()->set_integrator(integrator);
  s.mutable_render()->set_max_depth(8);
  return s;
}

// Light reflected towards kEye at `p` on the floor, by quadrature over every light.
double reference(const PreparedFrame& frame, const FloorMaterial& fm, const Vec3& p) {
  const Vec3 n(0, 1, 0), wo = (kEye - p).normalized();
  const Vec3 r = n * (2 * wo.dot(n)) - wo;
  auto reflected = [&](const Vec3&, const Vec3& wi) {
    double cosI = std::max(0.0f, wi.dot(n));
    double cosA = std::max(0.0f, wi.dot(r));
    return (fm.kd / M_PI + fm.ks * (fm.shininess + 2) / (2 * M_PI) * std::pow(cosA, fm.shininess)) *
           cosI;
  };
  double sum = 0;
  const auto& scene = frame.scene();
  for (const auto& light : frame.lights()) {
    if (const auto* area = dynamic_cast<const AreaLight*>(light.get())) {
      double L = area->power() / (kPi * area->shape().area);  // one-sided: power = L pi A
      sum += L * integrateOverPlanarLight(area->shape(), false, p, reflected);
    }
  }
  for (const auto& l : scene.lights())
    if (l.has_sphere())
      sum += l.sphere().radiance().r() *
             integrateOverSphereLight(
                 Vec3(l.sphere().center().x(), l.sphere().center().y(), l.sphere().center().z()),
                 static_cast<float>(l.sphere().radius()), p, reflected);
  return sum;
}

// The mean of `spp` samples of the radiance along the ray from kEye to `p`, and its standard
// error as if the samples were independent (they are stratified: the true error is smaller).
struct Estimate {
  double mean, standardError;
};
Estimate probe(const PreparedFrame& frame, const Vec3& p, int index, uint32_t spp,
               EmitterStrategies strategies) {
  PixelSampler sampler(frame.settings().seed, 0, index, 0, 4);
  Ray ray;
  ray.origin = kEye;
  ray.direction = (p - kEye).normalized();
  ray.time = 0;
  double sum = 0, sumSq = 0;
  for (uint32_t i = 0; i < spp; ++i) {
    sampler.startSample(i);
    double L = estimateRadiance(frame, ray, sampler, nullptr, nullptr, {}, strategies).x;
    sum += L;
    sumSq += L * L;
  }
  const double mean = sum / spp;
  return {mean, std::sqrt(std::max(0.0, sumSq / spp - mean * mean) / spp)};
}

const std::vector<Vec3> kProbes = {{0, 0, 0}, {0.3f, 0, 0.2f}, {-0.5f, 0, -0.3f}, {0.8f, 0, 0.6f}};

TEST(Mis, PathAndDistributedMatchQuadratureForEveryKindOfLight) {
  // 4096 samples, mean within four standard errors (as if the samples were independent) plus
  // 0.3% for the quadrature. MIS weights that did not sum to one (a density of the wrong size,
  // the zone grid transposed, a light picked with another probability than the weight says, the
  // wrong lobes in the light sample's weight) each failed 6 to 25 of these probes.
  for (auto integrator : {v1::INTEGRATOR_PATH, v1::INTEGRATOR_DISTRIBUTED})
    for (LightKind kind :
         {LightKind::kRect, LightKind::kDisk, LightKind::kTriangle, LightKind::kQuad,
          LightKind::kSphere, LightKind::kTwoRects, LightKind::kTenRects})
      for (const FloorMaterial& fm : {kDiffuse, kGlossy, kMixed}) {
        PreparedFrame frame(floorScene(fm, kind, integrator), ".", 0);
        for (size_t i = 0; i < kProbes.size(); ++i) {
          double ref = reference(frame, fm, kProbes[i]);
          Estimate got = probe(frame, kProbes[i], static_cast<int>(i), 4096,
                               EmitterStrategies::kMultipleImportance);
          EXPECT_NEAR(got.mean, ref, 4 * got.standardError + 0.003 * ref + 1e-5)
              << (integrator == v1::INTEGRATOR_PATH ? "path" : "distributed") << ", "
              << nameOf(kind) << ", " << fm.name << ", probe " << i;
        }
      }
}

TEST(Mis, ShadowRaysReachASphereLightsRim) {
  // In a larger scene (a 40 x 40 floor: the ray offsets grow with the scene's radius) shadow
  // rays aimed from the unoffset hit met the sphere's own surface early near its rim, where the
  // origin's offset over the grazing cosine exceeds the far end's, and the diffuse floor lost
  // 2.1-2.6% of the sphere's light. Distributed integrator on a diffuse floor: light samples
  // alone, nothing for MIS to make up.
  v1::Scene s = floorScene(kDiffuse, LightKind::kSphere, v1::INTEGRATOR_DISTRIBUTED);
  auto* floor = s.mutable_objects(0)->mutable_quad();
  *floor->mutable_corner() = vec(-20, 0, -20);
  *floor->mutable_edge1() = vec(0, 0, 40);
  *floor->mutable_edge2() = vec(40, 0, 0);
  PreparedFrame frame(s, ".", 0);
  for (size_t i = 0; i < kProbes.size(); ++i) {
    double ref = reference(frame, kDiffuse, kProbes[i]);
    Estimate got =
        probe(frame, kProbes[i], static_cast<int>(i), 4096, EmitterStrategies::kMultipleImportance);
    EXPECT_NEAR(got.mean, ref, 4 * got.standardError + 0.003 * ref) << "probe " << i;
  }
}

TEST(Mis, PowerHeuristicStaysFiniteForHugeDensities) {
  // A light's density at a grazing angle can pass sqrt(FLT_MAX), where the squares overflow.
  EXPECT_FLOAT_EQ(powerHeuristic(1e25f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(powerHeuristic(1.0f, 1e25f), 0.0f);
  EXPECT_FLOAT_EQ(powerHeuristic(1e25f, 1e25f), 0.5f);
  EXPECT_FLOAT_EQ(powerHeuristic(3.0f, 1.0f), 0.9f);
  EXPECT_FLOAT_EQ(powerHeuristic(0.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(powerHeuristic(2.0f, 0.0f), 1.0f);
}

// The squared error over the probes and eight seeds at `spp` samples, relative to the squared
// reference (probes off the highlight, whose reference is near zero, count for little).
double relativeError(LightKind kind, const FloorMaterial& fm, uint32_t spp,
                     EmitterStrategies strategies) {
  v1::Scene s = floorScene(fm, kind, v1::INTEGRATOR_PATH);
  double error = 0, norm = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    s.mutable_render()->set_seed(seed);
    PreparedFrame frame(s, ".", 0);
    for (size_t i = 0; i < kProbes.size(); ++i) {
      double ref = reference(frame, fm, kProbes[i]);
      double got = probe(frame, kProbes[i], static_cast<int>(i), spp, strategies).mean;
      error += (got - ref) * (got - ref);
      norm += ref * ref;
    }
  }
  return error / norm;
}

TEST(Mis, CutsTheErrorOfGlossyHighlightsAtEqualSamples) {
  // A sharp lobe (Phong exponent 1000, about 2 degrees wide) reflecting lights of about 25 and
  // 15 degrees: light samples rarely fall in the lobe, BSDF samples nearly always reach the
  // light. Deterministic samples make the ratios fixed numbers: MIS / light samples alone
  // measured 0.0076 (rectangle) and 0.048 (sphere); asserted below 0.1.
  const FloorMaterial sharp{"sharp gloss", 0, 0.8, 1000};
  for (LightKind kind : {LightKind::kRect, LightKind::kSphere}) {
    double lightOnly = relativeError(kind, sharp, 16, EmitterStrategies::kLightSamplesOnly);
    double mis = relativeError(kind, sharp, 16, EmitterStrategies::kMultipleImportance);
    EXPECT_LT(mis, 0.1 * lightOnly)
        << nameOf(kind) << ": light only " << lightOnly << ", MIS " << mis;
  }
  // A diffuse floor: light samples are the better strategy there, and MIS keeps their error
  // (measured ratio 0.991; asserted below 1.1).
  double lightOnly =
      relativeError(LightKind::kRect, kDiffuse, 16, EmitterStrategies::kLightSamplesOnly);
  double mis =
      relativeError(LightKind::kRect, kDiffuse, 16, EmitterStrategies::kMultipleImportance);
  EXPECT_LT(mis, 1.1 * lightOnly);
}

}  // namespace
}  // namespace tessera
