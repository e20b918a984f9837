#include "renderer/render_plan.h"

#include <Imath/ImathBox.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "renderer/camera.h"
#include "renderer/lights.h"
#include "renderer/proto_conversions.h"
#include "renderer/radiosity/radiosity_settings_proto.h"
#include "renderer/scene_geometry.h"
#include "renderer/scene_loader.h"
#include "renderer/surface_detail.h"

namespace tessera {
namespace {

// The patch mesh's own rule: a triangle is cut into n x n patches per side, n the power of two
// at or above its longest edge over the patch size (1/16 of the diagonal when unset).
// Form-factor rays per second on one core, for the plan's cost estimate (docs/PERFORMANCE.md:
// 6-15 M/s for the hemicube on the shared 2-core machine).
constexpr int kPlanRaysPerSecond = 10;
// Shot contributions (one shooter to one patch its row sees) per second on one core, with the
// rounds' merging: 20-35 M/s on that machine (docs/PERFORMANCE.md, "A cheap hybrid").
constexpr int kPlanContributionsPerSecond = 30;

// Progressive shots per patch to reach `threshold` unshot power: the Cornell box's 1,016
// patches take 2.7 per patch at 1%, 1.8 at 3%, 1.0 at 10% (its walls pass light around evenly;
// rooms that keep more of it take more).
double shotsPerPatch(double threshold) {
  return std::max(0.4, 0.6 * std::log(1.0 / threshold));
}

struct PatchEstimate {
  int64_t patches = 0, cheapPatches = 0;
};

PatchEstimate estimatePatches(const v1::Scene& scene, const SceneGeometry& g) {
  struct Triangle {
    Vec3 a, b, c;
    bool twoSided;
  };
  std::vector<Triangle> triangles;
  Imath::Box3f bounds;
  for (int i = 0; i < scene.objects_size() && i < static_cast<int>(g.objects.size()); ++i) {
    const SceneObject& o = g.objects[i];
    if (o.kind != SceneObject::Kind::kMesh || o.moving) continue;
    for (size_t t = 0; t < o.mesh.triangleMaterial.size(); ++t) {
      const auto& p = o.mesh.positions;
      const auto& idx = o.mesh.indices;
      triangles.push_back({p[idx[3 * t]], p[idx[3 * t + 1]], p[idx[3 * t + 2]],
                           g.materials.materials[o.mesh.triangleMaterial[t]].twoSided});
    }
  }
  for (const auto& l : scene.lights()) {
    if (!l.has_rect()) continue;
    Vec3 c = toVec3(l.rect().corner()), e1 = toVec3(l.rect().edge1()),
         e2 = toVec3(l.rect().edge2());
    triangles.push_back({c, c + e1, c + e1 + e2, l.rect().two_sided()});
    triangles.push_back({c, c + e1 + e2, c + e2, l.rect().two_sided()});
  }
  for (const auto& t : triangles) {
    bounds.extendBy(t.a);
    bounds.extendBy(t.b);
    bounds.extendBy(t.c);
  }
  const double diagonal = bounds.isEmpty() ? 0.0 : bounds.size().length();
  auto count = [&](double patchSize) -> int64_t {
    if (!(patchSize > 0)) return static_cast<int64_t>(triangles.size());
    int64_t patches = 0;
    for (const auto& t : triangles) {
      double longest = std::max({(t.b - t.a).length(), (t.c - t.b).length(), (t.a - t.c).length()});
      double cells = std::min(std::ceil(longest / patchSize - 1e-9), 1e6);
      int64_t n = 1;
      while (n < cells) n *= 2;
      patches += n * n * (t.twoSided ? 2 : 1);
    }
    return patches;
  };
  const double set = scene.render().radiosity().patch_size();
  return {count(set > 0 ? set : diagonal / 16.0),
          count(set > 0 ? set : diagonal / kHybridPatchDivisor)};
}

const char* requestedName(v1::Integrator integrator) {
  switch (integrator) {
    case v1::INTEGRATOR_PATH:
      return "path";
    case v1::INTEGRATOR_RADIOSITY:
      return "radiosity";
    case v1::INTEGRATOR_HYBRID:
      return "hybrid";
    default:
      return "distributed";
  }
}

}  // namespace

ShutterInterval frameShutter(const v1::Scene& scene, int frame) {
  const auto& tl = scene.timeline();
  double fps = tl.has_fps() ? tl.fps() : 24.0;
  double frameTime = frame / fps;
  return {frameTime + tl.shutter_open(), frameTime + tl.shutter_close()};
}

GeometrySummary summarizeGeometry(const v1::Scene& scene, const SceneGeometry& g) {
  GeometrySummary s;
  const auto& materials = g.materials.materials;
  for (int i = 0; i < scene.objects_size() && i < static_cast<int>(g.objects.size()); ++i) {
    const SceneObject& o = g.objects[i];
    if (o.kind == SceneObject::Kind::kMesh) {
      // A moving mesh whose triangles were all dropped has no geometry to move.
      if (o.moving && !o.mesh.indices.empty()) s.movingObjects++;
      for (int m : o.mesh.triangleMaterial) {
        if (materials[m].hasDiffuse()) s.anyDiffuse = true;
        if (materials[m].isEmissive() && !o.moving) s.radiosityEmitters = true;
      }
      // Counted as the renderer makes them (an emissive quad is one light).
      s.areaLights += static_cast<int>(meshEmitters(o, g.materials).size());
    } else {
      if (o.moving) s.movingObjects++;
      if (materials[o.material].hasDiffuse()) s.anyDiffuse = true;
      // Sampled as a sphere light, and meshed into the solve, which shoots from it.
      if (emissiveStaticSphere(o, g.materials)) {
        s.areaLights++;
        s.radiosityEmitters = true;
      }
    }
  }
  for (const auto& l : scene.lights()) {
    switch (l.shape_case()) {
      case v1::Light::kPoint:
      case v1::Light::kSpot:
        s.pointLights++;
        s.radiosityEmitters = true;
        break;
      case v1::Light::kRect:
      case v1::Light::kDisk:
        s.areaLights++;
        s.radiosityEmitters = true;  // meshed as a static emitter (a quad, a disk)
        break;
      case v1::Light::kSphere:
        s.areaLights++;  // traced only (radiosity_bridge.cpp)
        break;
      default:
        break;
    }
  }
  for (const auto& source : g.materials.sources)
    if (wantsSurfaceDetail(source)) s.surfaceDetailMaterials++;
  const PatchEstimate patches = estimatePatches(scene, g);
  s.estimatedPatches = patches.patches;
  s.estimatedCheapPatches = patches.cheapPatches;
  return s;
}

RenderPlan planFrame(const v1::Scene& scene, int frame, const GeometrySummary& g) {
  RenderPlan plan;
  const ShutterInterval shutter = frameShutter(scene, frame);
  const Camera camera(scene.camera(), shutter.open, shutter.close);
  plan.cameraMoves = camera.moves();
  plan.lensSampling = camera.hasLens();
  plan.movingObjects = g.movingObjects;
  plan.pointLights = g.pointLights;
  plan.areaLights = g.areaLights;
  plan.needsRadiosity = g.anyDiffuse && g.pointLights + g.areaLights > 0;
  plan.channels = outputChannels(scene);
  const auto requested = scene.render().integrator();
  switch (requested) {
    case v1::INTEGRATOR_PATH:
      plan.integrator = IntegratorKind::kPath;
      break;
    case v1::INTEGRATOR_RADIOSITY:
      plan.integrator = IntegratorKind::kRadiosity;
      plan.radiosity = true;
      break;
    case v1::INTEGRATOR_HYBRID:
      plan.integrator = IntegratorKind::kHybrid;
      plan.radiosity = true;
      break;
    case v1::INTEGRATOR_DISTRIBUTED:
      plan.integrator = IntegratorKind::kDistributed;
      break;
    default: {
      const uint32_t spp = effectiveSettings(scene).samplesPerPixel;
      if (!plan.needsRadiosity) {
        plan.notes.push_back("integrator: distributed (auto; no diffuse interreflection to model)");
      } else if (!g.radiosityEmitters) {
        plan.notes.push_back(
            "integrator: distributed (auto; diffuse interreflection, but no light that radiosity "
            "can shoot from: sphere and environment lights are traced only)");
      } else if (spp > kAutoHybridMaxSamples) {
        plan.integrator = IntegratorKind::kPath;
        plan.notes.push_back(fmt::format(
            "integrator: path (auto; diffuse interreflection at {} samples per pixel, more than "
            "{}: there the path tracer's noise falls below the gathering hybrid's radiosity "
            "bias, and it converges without bias)",
            spp, kAutoHybridMaxSamples));
      } else {
        plan.integrator = IntegratorKind::kHybrid;
        plan.radiosity = true;
        plan.cheapRadiosity = true;
        if (spp >= kAutoGatherMinSamples) {
          plan.gatherBounces = 1;
          plan.notes.push_back(fmt::format(
              "integrator: hybrid with a final gather (auto; diffuse interreflection at {} "
              "samples per pixel, from {} to {}: one traced diffuse bounce with direct light at "
              "its end, coarse radiosity beyond it; the patches' error is averaged over each "
              "point's hemisphere, so the bias stays below the noise at these sample counts)",
              spp, kAutoGatherMinSamples, kAutoHybridMaxSamples));
        } else {
          plan.notes.push_back(fmt::format(
              "integrator: hybrid (auto; diffuse interreflection at {} samples per pixel, fewer "
              "than {}: coarse radiosity for diffuse indirect light, distributed ray tracing for "
              "direct light and specular paths, the fastest way to this image's noise level)",
              spp, kAutoGatherMinSamples));
        }
      }
    }
  }
  if (requested != v1::INTEGRATOR_AUTO)
    plan.notes.push_back(fmt::format("integrator: {} (requested)", requestedName(requested)));
  plan.notes.push_back(
      plan.movingObjects
          ? fmt::format("motion blur: {} moving object(s) get motion geometry", plan.movingObjects)
          : "motion blur: nothing moves within the shutter; no motion geometry");
  plan.notes.push_back(plan.cameraMoves ? "camera: moves within the shutter"
                                        : "camera: static within the shutter");
  plan.notes.push_back(plan.lensSampling ? "lens: thin lens, rays distributed over the aperture"
                                         : "lens: pinhole, no lens samples drawn");
  plan.notes.push_back(
      fmt::format("lights: {} point/spot (one shadow ray each), {} area "
                  "(zone-stratified shadow rays)",
                  plan.pointLights, plan.areaLights));
  const auto& env = scene.environment();
  if (!env.map().empty()) {
    const bool sampled = !env.has_as_light() || env.as_light();
    plan.notes.push_back(
        fmt::format("environment: map '{}'{}{}", env.map(),
                    sampled ? ", importance-sampled as a light (MIS with BSDF rays)"
                            : ", background only (not sampled as a light)",
                    env.reflection_mapping() ? "; reflection mapping for mirror and glass" : ""));
  }
  if (g.surfaceDetailMaterials)
    plan.notes.push_back(
        fmt::format("surface detail: {} textured material(s); camera rays carry differentials for "
                    "filtered lookups",
                    g.surfaceDetailMaterials));
  if (plan.radiosity) {
    // The form factors are most of the cost: about one row per shooter (progressive refinement
    // shoots every patch, or group of g x g patches, that receives light; rows are cached), each
    // row a hemicube of 3 res^2
    // rays or raySamples rays per receiver. Then the shots: each adds to the patches its row
    // sees, about 0.45 per ray of a coarse hemicube row (the Cornell box at hemicube 12: 527k
    // contributions in 2,736 shots of 432-ray rows).
    const auto& proto = scene.render().radiosity();
    const radiosity::RadiositySettings settings = radiosity::fromProto(proto);
    const bool cheap = plan.cheapRadiosity;
    const int resolution = cheap && !proto.has_hemicube_resolution() ? kHybridHemicubeResolution
                                                                     : settings.hemicubeResolution;
    const double threshold = cheap && !proto.has_shooting_threshold() ? kHybridShootingThreshold
                                                                      : settings.shootingThreshold;
    const double n = static_cast<double>(cheap ? g.estimatedCheapPatches : g.estimatedPatches);
    const bool hemicube = settings.method == radiosity::FormFactorMethod::kHemicube;
    const bool progressive = settings.solver == radiosity::RadiositySolver::kProgressive;
    const int group = cheap && !proto.has_shooter_group() && hemicube && progressive
                          ? kHybridShooterGroup
                          : settings.shooterGroup;
    const double shooters = std::max(1.0, n / (group * group));
    const double raysPerRow =
        hemicube ? 3.0 * resolution * resolution : n * static_cast<double>(settings.raySamples);
    const double rays = shooters * raysPerRow;
    const double contributions = progressive ? shotsPerPatch(threshold) * shooters *
                                                   std::min(hemicube ? 0.45 * raysPerRow : n, n)
                                             : 0.0;
    const double seconds =
        rays / (kPlanRaysPerSecond * 1e6) + contributions / (kPlanContributionsPerSecond * 1e6);
    plan.notes.push_back(fmt::format(
        "radiosity: about {:.0f} patches{} (hemicube {}, stop at {:.3g}% unshot); about {:.3g} M "
        "form-factor rays and {:.3g} M shot contributions, roughly {:.2g} s on one core at {} M "
        "rays/s and {} M contributions/s (estimated, not solved for the plan: patches counted "
        "from the triangles' edges)",
        n,
        group > 1 ? fmt::format(" shot from about {:.0f} groups of {} x {}", shooters, group, group)
                  : std::string(),
        resolution, 100.0 * threshold, rays * 1e-6, contributions * 1e-6, seconds,
        kPlanRaysPerSecond, kPlanContributionsPerSecond));
  }
  std::string channels;
  for (const auto& c : plan.channels) channels += (channels.empty() ? "" : ", ") + c;
  plan.notes.push_back("channels: " + channels);
  return plan;
}

std::vector<std::string> outputChannels(const v1::Scene& scene) {
  std::vector<std::string> names = {"R", "G", "B", "A"};
  for (const auto& c : scene.render().output().channels()) {
    if (c == "depth") names.push_back("Z");
    if (c == "normal") names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
    if (c == "albedo") names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
    if (c == "samples") names.push_back("samples.Y");
    if (c == "variance") names.insert(names.end(), {"variance.R", "variance.G", "variance.B"});
  }
  return names;
}

}  // namespace tessera
