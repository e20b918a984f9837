#pragma once
// The render stage's input for one frame: what the build stage made (materials, geometry with
// motion steps, lights, textures, the environment and the Embree scene), the frame's plan and,
// when the plan uses one, its radiosity solution. Immutable and safe to share between threads.
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/lights.h"
#include "renderer/materials.h"
#include "renderer/render_plan.h"
#include "renderer/scene_geometry.h"
#include "renderer/scene_loader.h"
#include "renderer/surface_detail.h"
#include "renderer/textures/environment.h"
#include "renderer/util/math.h"

namespace tessera {

class EmbreeScene;
struct EmbreeHit;
class RadiositySolutionView;  // diffuse light from a radiosity solution

// A ray's hit, in world space.
struct SurfaceHit {
  Vec3 p{0, 0, 0};         // the point, reconstructed on the surface (barycentric or projected)
  Vec3 ng{0, 0, 1};        // unit geometric normal, on the front side
  Vec3 ns{0, 0, 1};        // unit shading normal, same side as ng
  Vec2 barycentric{0, 0};  // Embree's (u, v) on a triangle: p = (1-u-v) p0 + u p1 + v p2
  Vec2 uv{0, 0};           // surface parameterisation (OBJ texcoords where present)
  float t = 0;             // ray distance
  bool frontFace = true;
  // False for emitters that next-event estimation does not sample (a moving emissive sphere,
  // the inside of an emitting sphere): their emission is then counted wherever a ray finds it.
  // Emissive mesh triangles, moving ones too (sampled where they are at shutter open), and
  // static emissive spheres are lights.
  bool emitterSampled = false;
  const Material* material = nullptr;
  int object = -1;
  int primitive = -1;
  Vec3 objectP{0, 0, 0};  // the point in object space (for solid textures)
};

// The build stage's output: everything of the frame that does not depend on the plan.
struct FrameBuild {
  FrameBuild();
  ~FrameBuild();
  v1::Scene scene;
  int frame = 0;
  EffectiveSettings settings;
  std::unique_ptr<Camera> camera;
  SceneGeometry geometry;  // the scene's objects, then the area lights' geometry
  SceneLights lights;
  std::unique_ptr<textures::ImageTextures> textures;  // null when no material uses one
  std::vector<SurfaceDetail> surfaceDetails;          // Material::surfaceDetail indexes it
  std::unique_ptr<textures::Environment> environmentMap;
  bool environmentSampled = false;
  bool reflectionMapping = false;
  Color background{0, 0, 0};
  std::unique_ptr<EmbreeScene> embree;
  // Every file the build read (environment map, OBJ and MTL files, image maps), as
  // sceneFiles lists them.
  std::vector<std::filesystem::path> files;

  // Mean diffuse reflectivity of a material over its surface, for radiosity patches: the
  // texture's mean colour times Kd (or the procedural's mean); the final shading multiplies by
  // the texture at the pixel.
  Color radiosityReflectivity(int materialIndex) const;
};

// Validates `scene` and builds frame `frame`; asset paths resolve against `assetRoot`. Throws
// SceneError naming the field.
std::shared_ptr<const FrameBuild> buildFrame(const v1::Scene& scene,
                                             const std::filesystem::path& assetRoot, int frame);

class PreparedFrame {
 public:
  // `radiosity`: the solution the plan asks for (null: none; a hybrid plan then renders as
  // distributed).
  PreparedFrame(std::shared_ptr<const FrameBuild> build, RenderPlan plan,
                std::shared_ptr<const RadiositySolutionView> radiosity);
  // Builds and plans the frame, with the given radiosity solution (none by default).
  PreparedFrame(const v1::Scene& scene, const std::filesystem::path& assetRoot, int frame,
                std::shared_ptr<const RadiositySolutionView> radiosity = nullptr);
  PreparedFrame(const PreparedFrame&) = delete;
  PreparedFrame& operator=(const PreparedFrame&) = delete;

  std::optional<SurfaceHit> intersect(const Ray& ray,
                                      float tMax = std::numeric_limits<float>::infinity()) const;
  // hits[i] = intersect(rays[i]) for every ray, the same bits, but traced together as Embree
  // packets when the scene's packet kernels give the single-ray bits (triangle meshes only): a
  // pixel's camera rays start together and point alike, and share one traversal.
  void intersectCoherent(std::span<const Ray> rays,
                         std::span<std::optional<SurfaceHit>> hits) const;
  // True when something blocks the segment from `from` (a surface point with normal `n`)
  // in direction `dir` up to `distance` (the far end is shortened by its own offset).
  bool occluded(const Vec3& from, const Vec3& n, const Vec3& dir, float distance, float time) const;
  // A ray leaving a surface point in `dir`, offset along the geometric normal to the side
  // `dir` is on by a distance that scales with the point's magnitude (float error bound).
  Ray spawnRay(const SurfaceHit& hit, const Vec3& dir, float time) const;
  float offsetFor(const Vec3& p) const;
  // True when nothing blocks the ray from the surface point `from` (normal `n`) to infinity.
  bool escapes(const Vec3& from, const Vec3& n, const Vec3& dir, float time) const;

  const FrameBuild& build() const { return *build_; }
  const std::shared_ptr<const FrameBuild>& sharedBuild() const { return build_; }
  const Camera& camera() const { return *build_->camera; }
  const EffectiveSettings& settings() const { return build_->settings; }
  const RenderPlan& plan() const { return plan_; }
  const std::vector<std::unique_ptr<Light>>& lights() const { return build_->lights.lights; }
  // Cumulative light power for choosing one light among many.
  const std::vector<float>& lightPowerCdf() const { return build_->lights.powerCdf; }
  // Radiance of rays that leave the scene: the environment map, or the constant colour.
  Color background(const Vec3& dir) const {
    return build_->environmentMap ? build_->environmentMap->radiance(dir) : build_->background;
  }
  // The environment when it lights the scene by next-event estimation (a map with as_light),
  // else null: a constant colour is found by BSDF-sampled rays only.
  const textures::Environment* environmentLight() const {
    return build_->environmentSampled ? build_->environmentMap.get() : nullptr;
  }
  // Mirror and glass directions look the environment up instead of tracing (the seed's fast
  // mode).
  bool reflectionMapping() const { return build_->reflectionMapping; }
  // A material's surface detail (Material::surfaceDetail indexes it).
  const SurfaceDetail& surfaceDetail(int index) const { return build_->surfaceDetails[index]; }
  // True when some material has surface detail (camera rays then carry differentials).
  bool hasSurfaceDetail() const { return !build_->surfaceDetails.empty(); }
  // The frame's image textures (null when no material uses one).
  const textures::ImageTextures* imageTextures() const { return build_->textures.get(); }
  Color radiosityReflectivity(int materialIndex) const {
    return build_->radiosityReflectivity(materialIndex);
  }
  int frame() const { return build_->frame; }
  const v1::Scene& scene() const { return build_->scene; }
  const std::vector<std::string>& warnings() const { return build_->geometry.warnings; }
  const RadiositySolutionView* radiosity() const { return radiosity_.get(); }
  const std::vector<Material>& materials() const { return build_->geometry.materials.materials; }
  float sceneRadius() const { return build_->geometry.sceneRadius; }
  const EmbreeScene& embree() const { return *build_->embree; }
  const std::vector<SceneObject>& objects() const { return build_->geometry.objects; }

 private:
  // Fills `hit` (default-constructed) from Embree's hit of `ray`.
  void describeHit(const Ray& ray, const EmbreeHit& embreeHit, SurfaceHit& hit) const;

  std::shared_ptr<const FrameBuild> build_;
  RenderPlan plan_;
  std::shared_ptr<const RadiositySolutionView> radiosity_;
};

}  // namespace tessera
