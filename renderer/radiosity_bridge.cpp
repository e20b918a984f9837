#include "renderer/radiosity_bridge.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "renderer/proto_conversions.h"
#include "renderer/radiosity/quadric_mesh.h"
#include "renderer/radiosity/radiosity_lookup.h"
#include "renderer/radiosity/radiosity_settings_proto.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/radiosity_view.h"

namespace tessera {
namespace {

radiosity::SolutionCache& processCache() {
  static radiosity::SolutionCache cache;
  return cache;
}

// Static spheres and disks are meshed into the solve: the scene's spheres, and disk lights
// (appended after the scene's objects), which the solve shoots from as it shoots from a rect
// light's quad. Sphere lights stay traced only: meshed, they made a test room's indirect light
// about 8% too bright (HybridBias, not yet understood), so the solve does not shoot from them.
bool quadricInSolve(const FrameBuild& build, size_t object) {
  const SceneObject& o = build.geometry.objects[object];
  const bool light = object >= static_cast<size_t>(build.scene.objects_size());
  return (o.kind == SceneObject::Kind::kSphere && !o.moving && !light) ||
         (o.kind == SceneObject::Kind::kDisk && light);
}

// Edges of 1/24 of the circumference, or the scene's patch size when smaller (the patch mesher
// splits longer edges further), so the mesh follows the curve closely at any patch size.
radiosity::QuadricMesh quadricMesh(const FrameBuild& build, const SceneObject& o) {
  double edge = 2.0 * M_PI * o.radius / 24.0;
  const double patchSize = build.scene.render().radiosity().patch_size();
  if (patchSize > 0) edge = std::min(edge, patchSize);
  if (o.kind == SceneObject::Kind::kDisk)
    return radiosity::meshDisk(o.centre, o.normal, o.radius, edge);
  return radiosity::meshSphere(o.centre, o.radius, edge);
}

// Per object: the mesh of a sphere or disk in the solve (null for other objects), as
// radiosityInput made it, to find a hit on the exact surface on it.
using QuadricMeshes = std::vector<std::shared_ptr<const radiosity::QuadricMesh>>;
QuadricMeshes quadricMeshes(const FrameBuild& build) {
  QuadricMeshes meshes(build.geometry.objects.size());
  for (size_t oi = 0; oi < meshes.size(); ++oi)
    if (quadricInSolve(build, oi))
      meshes[oi] =
          std::make_shared<radiosity::QuadricMesh>(quadricMesh(build, build.geometry.objects[oi]));
  return meshes;
}

class SolutionView final : public RadiositySolutionView {
 public:
  SolutionView(std::shared_ptr<const radiosity::RadiositySolution> solution,
               std::vector<std::vector<RadiosityTriangleRef>> refs, QuadricMeshes quadrics)
      : solution_(std::move(solution)), refs_(std::move(refs)), quadrics_(std::move(quadrics)) {}

  Color radiance(const SurfaceHit& hit) const override {
    auto s = sample(hit);
    if (s.patch < 0) {
      const Material& m = *hit.material;
      return (hit.frontFace || m.twoSided) ? m.emission : Color(0, 0, 0);
    }
    return s.radiosity * kInvPi;
  }

  Color indirectIrradiance(const SurfaceHit& hit) const override {
    auto s = sample(hit);
    if (s.patch < 0) return Color(0, 0, 0);
    // The solution stores reflected exitance rho H; the integrator wants H itself, so that
    // the albedo at the pixel (textured or not) can multiply it.
    const Imath::C3f& rho = solution_->patchReflectivity[s.patch];
    Color h(0, 0, 0);
    for (int c = 0; c < 3; ++c) h[c] = rho[c] > 0 ? s.indirect[c] / rho[c] : 0.0f;
    return h;
  }

 private:
  radiosity::RadiositySample sample(const SurfaceHit& hit) const {
    if (hit.object < 0 || hit.object >= static_cast<int>(refs_.size())) return {};
    const auto& perObject = refs_[hit.object];
    if (hit.primitive < 0 || hit.primitive >= static_cast<int>(perObject.size())) return {};
    const RadiosityTriangleRef& ref = perObject[hit.primitive];
    if (ref.surface < 0) return {};
    // Cohen et al.'s ambient term stands in for the power still unshot, also when the solve
    // stopped at its threshold: without it the image lacks that share of the indirect light
    // (1 to 2% of the mean in rooms at the cheap hybrid's 1% threshold, HybridBias tests).
    constexpr bool kWithAmbient = true;
    if (hit.object < static_cast<int>(quadrics_.size()) && quadrics_[hit.object]) {
      const radiosity::QuadricMeshPoint at =
          radiosity::locateOnQuadric(*quadrics_[hit.object], hit.p);
      return radiosity::lookupRadiosity(*solution_, ref.surface, at.triangle, at.u, at.v,
                                        !hit.frontFace, kWithAmbient);
    }
    float u = hit.barycentric.x, v = hit.barycentric.y;
    if (ref.swapped) std::swap(u, v);
    return radiosity::lookupRadiosity(*solution_, ref.surface, ref.triangle, u, v, !hit.frontFace,
                                      kWithAmbient);
  }

  std::shared_ptr<const radiosity::RadiositySolution> solution_;
  std::vector<std::vector<RadiosityTriangleRef>> refs_;
  QuadricMeshes quadrics_;
};

double surfacesDiagonal(const std::vector<radiosity::RadiositySurface>& surfaces) {
  Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& s : surfaces)
    for (const auto& p : s.positions)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], p[c]);
        hi[c] = std::max(hi[c], p[c]);
      }
  return lo.x <= hi.x ? (hi - lo).length() : 0.0;
}

}  // namespace

radiosity::RadiositySettings radiositySettingsFor(const v1::RadiositySettings& proto, bool cheap,
                                                  const RadiosityInput& input) {
  radiosity::RadiositySettings s = radiosity::fromProto(proto);
  if (!cheap) return s;
  // The hybrid traces direct light and specular paths itself; radiosity only carries the
  // smooth indirect term. At few samples per pixel noise outweighs the bias of coarse patches
  // and a coarse hemicube (docs/PERFORMANCE.md, "time to accuracy"). Fields the scene sets
  // are kept.
  if (!(proto.patch_size() > 0))
    s.patchSize = surfacesDiagonal(input.surfaces) / kHybridPatchDivisor;
  if (!proto.has_hemicube_resolution()) {
    s.hemicubeResolution = kHybridHemicubeResolution;
    if (!proto.has_hemicube_origins()) s.hemicubeOrigins = kHybridHemicubeOrigins;
  }
  if (!proto.has_shooting_threshold()) s.shootingThreshold = kHybridShootingThreshold;
  if (!proto.has_shooter_group() && s.solver == radiosity::RadiositySolver::kProgressive &&
      s.method == radiosity::FormFactorMethod::kHemicube)
    s.shooterGroup = kHybridShooterGroup;
  radiosity::validate(s);
  return s;
}

RadiosityInput radiosityInput(const FrameBuild& frame) {
  RadiosityInput in;
  const auto& objects = frame.geometry.objects;
  const auto& materials = frame.geometry.materials.materials;
  in.refs.resize(objects.size());
  for (size_t oi = 0; oi < objects.size(); ++oi) {
    const auto& o = objects[oi];
    if (quadricInSolve(frame, oi)) {
      // One surface of the quadric's mesh, front side out (a disk's normal side); its one
      // primitive refers to it (the view finds the triangle under a hit with locateOnQuadric).
      const Material& m = materials[o.material];
      const radiosity::QuadricMesh mesh = quadricMesh(frame, o);
      radiosity::RadiositySurface s;
      s.name = fmt::format("{} / {}", o.name, m.name.empty() ? "material" : m.name);
      const Color rho = frame.radiosityReflectivity(o.material);
      for (int c = 0; c < 3; ++c) {
        s.reflectivity[c] = std::clamp(rho[c], 0.0f, 0.999f);
        s.emission[c] = kPi * m.emission[c];
      }
      s.twoSided = o.kind == SceneObject::Kind::kDisk && m.twoSided;
      s.positions = mesh.positions;
      s.triangles = mesh.triangles;
      if (m.isEmissive()) in.hasEmitters = true;
      in.surfaces.push_back(std::move(s));
      in.refs[oi] = {{static_cast<int>(in.surfaces.size() - 1), 0, false}};
      continue;
    }
    if (o.kind != SceneObject::Kind::kMesh || o.moving) continue;
    const auto& mesh = o.mesh;
    in.refs[oi].resize(mesh.triangleMaterial.size());
    // Surfaces reflect on their front side (the side their normals or winding face), as in the
    // radiosity literature; a material with two_sided set reflects on both.
    std::map<int, int> surfaceOfMaterial;
    for (size_t t = 0; t < mesh.triangleMaterial.size(); ++t) {
      int mi = mesh.triangleMaterial[t];
      const Material& m = materials[mi];
      auto it = surfaceOfMaterial.find(mi);
      if (it == surfaceOfMaterial.end()) {
        radiosity::RadiositySurface s;
        s.name = fmt::format("{} / {}", o.name, m.name.empty() ? "material" : m.name);
        // Patches take the mean albedo of a textured material; the pixel's own texture value
        // multiplies the indirect light at shading time, so detail survives a coarse mesh.
        const Color rho = frame.radiosityReflectivity(mi);
        for (int c = 0; c < 3; ++c) {
          s.reflectivity[c] = std::clamp(rho[c], 0.0f, 0.999f);
          s.emission[c] = kPi * m.emission[c];  // exitance of a diffuse emitter, E = pi L
        }
        s.twoSided = m.twoSided;
        if (m.isEmissive()) in.hasEmitters = true;
        in.surfaces.push_back(std::move(s));
        it = surfaceOfMaterial.emplace(mi, static_cast<int>(in.surfaces.size() - 1)).first;
      }
      auto& surface = in.surfaces[it->second];
      uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
      // The renderer's front side follows the author's vertex normals where they exist.
      bool swapped = false;
      if (!mesh.normals.empty()) {
        Vec3 ng = (mesh.positions[i1] - mesh.positions[i0])
                      .cross(mesh.positions[i2] - mesh.positions[i0]);
        Vec3 avg = mesh.normals[i0] + mesh.normals[i1] + mesh.normals[i2];
        swapped = avg.dot(ng) < 0;
      }
      uint32_t base = static_cast<uint32_t>(surface.positions.size());
      surface.positions.push_back(mesh.positions[i0]);
      surface.positions.push_back(mesh.positions[swapped ? i2 : i1]);
      surface.positions.push_back(mesh.positions[swapped ? i1 : i2]);
      surface.triangles.push_back({base, base + 1, base + 2});
      in.refs[oi][t] = {it->second, static_cast<int>(surface.triangles.size() - 1), swapped};
    }
  }
  // Point and spot lights light the patches directly (the solver keeps that light in B_direct,
  // so the hybrid integrator, which traces it, does not count it twice).
  for (const auto& l : frame.scene.lights()) {
    radiosity::RadiosityPointLight p;
    if (l.has_point()) {
      p.position = toVec3(l.point().position());
      p.intensity = toColor(l.point().intensity());
    } else if (l.has_spot()) {
      // The same smoothstep edge as SpotLight.
      p.position = toVec3(l.spot().position());
      p.intensity = toColor(l.spot().intensity());
      p.direction = normalizedSafe(toVec3(l.spot().direction()));
      double inner = std::min(l.spot().cone_degrees(), 180.0) * M_PI / 180.0;
      double outer =
          std::min(l.spot().cone_degrees() + l.spot().falloff_degrees(), 180.0) * M_PI / 180.0;
      p.cosCone = static_cast<float>(std::cos(inner));
      p.cosEdge = static_cast<float>(std::cos(outer));
    } else {
      continue;
    }
    in.pointLights.push_back(p);
    in.hasEmitters = true;
  }
  return in;
}

std::shared_ptr<const RadiositySolutionView> solveFrameRadiosity(
    const std::shared_ptr<const FrameBuild>& build, const RenderPlan& plan,
    const RadiositySnapshots* snapshots) {
  RadiosityInput input = radiosityInput(*build);
  const radiosity::RadiositySettings settings =
      radiositySettingsFor(build->scene.render().radiosity(), plan.cheapRadiosity, input);
  std::shared_ptr<const radiosity::RadiositySolution> solution;
  if (snapshots && snapshots->every > 0 && snapshots->show) {
    radiosity::SnapshotObserver observer;
    observer.every = snapshots->every;
    RenderPlan shown = plan;
    shown.integrator = IntegratorKind::kRadiosity;
    observer.onSnapshot = [&](const radiosity::RadiositySolution& partial) {
      const PreparedFrame frame(
          build, shown,
          std::make_shared<SolutionView>(std::make_shared<radiosity::RadiositySolution>(partial),
                                         input.refs, quadricMeshes(*build)));
      snapshots->show(frame, partial.report.shots);
    };
    solution = std::make_shared<radiosity::RadiositySolution>(
        radiosity::solveRadiosity(input.surfaces, input.pointLights, settings, observer));
    processCache().store(solution);
  } else {
    solution = radiosity::solveRadiosityCached(input.surfaces, settings, processCache(),
                                               input.pointLights);
  }
  return std::make_shared<SolutionView>(solution, std::move(input.refs), quadricMeshes(*build));
}

std::shared_ptr<const RadiositySolutionView> radiosityViewOf(
    const FrameBuild& build, const RenderPlan& plan,
    std::shared_ptr<const radiosity::RadiositySolution> solution) {
  RadiosityInput input = radiosityInput(build);
  const radiosity::RadiositySettings settings =
      radiositySettingsFor(build.scene.render().radiosity(), plan.cheapRadiosity, input);
  const uint64_t key = radiosity::solutionKey(input.surfaces, settings, input.pointLights);
  if (!solution || solution->key != key)
    throw std::runtime_error(fmt::format(
        "radiosity: the solution given for frame {} has key {}, the frame's radiosity input has "
        "key {}",
        build.frame, solution ? radiosity::keyToHex(solution->key) : std::string("(none)"),
        radiosity::keyToHex(key)));
  return std::make_shared<SolutionView>(std::move(solution), std::move(input.refs),
                                        quadricMeshes(build));
}

}  // namespace tessera
