#pragma once
// Everything needed to render one frame: materials, Embree geometry (with motion geometry
// only for objects that move within the shutter), lights, camera and settings. Immutable after
// construction and safe to share between threads.
#include <Imath/ImathMatrix.h>
#include <embree3/rtcore.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/lights.h"
#include "renderer/materials.h"
#include "renderer/scene_loader.h"
#include "renderer/surface_detail.h"
#include "renderer/textures/environment.h"
#include "renderer/textures/image_textures.h"
#include "renderer/util/math.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

class RadiositySolutionView;  // optional diffuse indirect light for the hybrid integrator

// A ray's hit, in world space.
struct SurfaceHit {
  Vec3 p{0, 0, 0};         // the point, reconstructed on the surface (barycentric or projected)
  Vec3 ng{0, 0, 1};        // unit geometric normal, on the front side
  Vec3 ns{0, 0, 1};        // unit shading normal, same side as ng
  Vec2 barycentric{0, 0};  // Embree's (u, v) on a triangle: p = (1-u-v) p0 + u p1 + v p2
  Vec2 uv{0, 0};           // surface parameterisation (OBJ texcoords where present)
  float t = 0;             // ray distance
  bool frontFace = true;
  // False for emitters that next-event estimation does not sample (emissive spheres and
  // moving meshes): their emission is then counted wherever a ray finds it.
  bool emitterSampled = false;
  const Material* material = nullptr;
  int object = -1;
  int primitive = -1;
  Vec3 objectP{0, 0, 0};  // the point in object space (for solid textures)
};

// The integrator kinds after the plan has resolved "auto".
enum class IntegratorKind { kDistributed, kPath, kRadiosity, kHybrid };

// What the plan decided for this frame, and why (printed by `tessera plan`).
struct RenderPlan {
  IntegratorKind integrator = IntegratorKind::kDistributed;
  std::vector<std::string> notes;  // one line per decision
  int movingObjects = 0;
  bool cameraMoves = false;
  bool lensSampling = false;
  bool needsRadiosity = false;
  int pointLights = 0, areaLights = 0;
};

class PreparedFrame {
 public:
  PreparedFrame(const v1::Scene& scene, const std::filesystem::path& assetRoot, int frame);
  ~PreparedFrame();
  PreparedFrame(const PreparedFrame&) = delete;
  PreparedFrame& operator=(const PreparedFrame&) = delete;

  std::optional<SurfaceHit> intersect(const Ray& ray,
                                      float tMax = std::numeric_limits<float>::infinity()) const;
  // True when something blocks the segment from `from` (a surface point with normal `n`)
  // in direction `dir` up to `distance` (the far end is shortened by its own offset).
  bool occluded(const Vec3& from, const Vec3& n, const Vec3& dir, float distance, float time) const;
  // A ray leaving a surface point in `dir`, offset along the geometric normal to the side
  // `dir` is on by a distance that scales with the point's magnitude (float error bound).
  Ray spawnRay(const SurfaceHit& hit, const Vec3& dir, float time) const;
  float offsetFor(const Vec3& p) const;

  const Camera& camera() const { return *camera_; }
  const EffectiveSettings& settings() const { return settings_; }
  const RenderPlan& plan() const { return plan_; }
  const std::vector<std::unique_ptr<Light>>& lights() const { return lights_; }
  // Cumulative light power for choosing one light among many.
  const std::vector<float>& lightPowerCdf() const { return lightCdf_; }
  // Radiance of rays that leave the scene: the environment map, or the constant colour.
  Color background(const Vec3& dir) const;
  // The environment when it lights the scene by next-event estimation (a map with as_light),
  // else null: a constant colour is found by BSDF-sampled rays only.
  const textures::Environment* environmentLight() const {
    return environmentSampled_ ? environmentMap_.get() : nullptr;
  }
  // Mirror and glass directions look the environment up instead of tracing (the seed's fast
  // mode).
  bool reflectionMapping() const { return reflectionMapping_; }
  // True when nothing blocks the ray from the surface point `from` (normal `n`) to infinity.
  bool escapes(const Vec3& from, const Vec3& n, const Vec3& dir, float time) const;
  // A material's surface detail (Material::surfaceDetail indexes it).
  const SurfaceDetail& surfaceDetail(int index) const { return surfaceDetails_[index]; }
  // True when some material has surface detail (camera rays then carry differentials).
  bool hasSurfaceDetail() const { return !surfaceDetails_.empty(); }
  // The frame's image textures (null when no material uses one).
  const textures::ImageTextures* imageTextures() const { return textures_.get(); }
  // Mean diffuse reflectivity of a material over its surface, for radiosity patches:
  // the texture's mean colour times Kd (or the procedural's mean); the final shading
  // multiplies by the texture at the pixel.
  Color radiosityReflectivity(int materialIndex) const;
  int frame() const { return frame_; }
  const v1::Scene& scene() const { return scene_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const RadiositySolutionView* radiosity() const { return radiosity_.get(); }
  // Attaches a solved radiosity solution (before the frame is shared between threads).
  void attachRadiosity(std::unique_ptr<RadiositySolutionView> solution);
  RenderPlan& mutablePlan() { return plan_; }
  // World-space triangles of static diffuse geometry with material ids (for radiosity meshing).
  struct StaticTriangle {
    Vec3 p[3];
    int material;
    int object;
    int primitive;
  };
  std::vector<StaticTriangle> staticTriangles() const;
  const std::vector<Material>& materials() const { return materials_; }
  float sceneRadius() const { return sceneRadius_; }
  // The Embree scene itself, for benchmarks that compare against bare Embree calls.
  RTCScene embreeScene() const { return scene3_; }

  struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  // empty or one per position
    std::vector<Vec2> uvs;      // empty or one per position
    std::vector<uint32_t> indices;
    std::vector<int> triangleMaterial;
  };
  struct ObjectRecord {
    enum class Kind { kMesh, kSphere, kDisk } kind = Kind::kMesh;
    std::string name;
    Mesh mesh;             // world space when static, object space when moving
    Vec3 centre{0, 0, 0};  // sphere/disk
    Vec3 normal{0, 0, 1};  // disk
    float radius = 0;      // sphere/disk
    int material = 0;      // sphere/disk
    bool moving = false;
    bool emittersSampled = false;    // its emissive triangles are lights
    std::vector<Imath::M44f> steps;  // object-to-world at evenly spaced shutter times
    Imath::M44f worldToObject;       // inverse of steps[0], for object-space textures
  };
  const std::vector<ObjectRecord>& objects() const { return objects_; }

 private:
  void buildMaterials(const v1::Scene& scene);
  void buildObjects(const v1::Scene& scene, const std::filesystem::path& assetRoot);
  void buildLights(const v1::Scene& scene);
  void buildEmbree();
  void buildSurfaceDetail(const std::filesystem::path& assetRoot);
  void buildEnvironment(const v1::Scene& scene, const std::filesystem::path& assetRoot);
  void decideIntegrator(const v1::Scene& scene);
  int materialIndex(const std::string& name) const;
  Imath::M44f objectToWorldAt(const ObjectRecord& o, float time) const;

  v1::Scene scene_;
  int frame_;
  double shutterOpen_ = 0, shutterClose_ = 0;
  EffectiveSettings settings_;
  RenderPlan plan_;
  std::unique_ptr<Camera> camera_;
  std::vector<Material> materials_;
  std::vector<std::string> materialNames_;
  std::vector<ObjectRecord> objects_;
  std::vector<std::unique_ptr<Light>> lights_;
  std::vector<float> lightCdf_;
  std::vector<std::string> warnings_;
  Color background_{0, 0, 0};
  float sceneRadius_ = 1;
  RTCDevice device_ = nullptr;
  RTCScene scene3_ = nullptr;
  std::vector<RTCScene> instanceScenes_;
  std::unique_ptr<RadiositySolutionView> radiosity_;
  // Surface detail: the scene's and MTL's texture fields, kept until buildSurfaceDetail.
  std::vector<v1::Material> materialSources_;  // parallel to materials_ while building
  std::vector<std::string> materialOwners_;    // "materials[2] ('brick')" for messages
  std::unique_ptr<textures::ImageTextures> textures_;
  std::vector<SurfaceDetail> surfaceDetails_;
  std::unique_ptr<textures::Environment> environmentMap_;
  bool environmentSampled_ = false;
  bool reflectionMapping_ = false;
};

}  // namespace tessera
