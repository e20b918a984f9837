#pragma once
// Light sources. Point and spot lights take one shadow ray. Area lights (rectangles, disks,
// triangles of emissive meshes) are divided into zones of equal area; a shadow ray picks a zone
// with probability proportional to the zone's intensity times its projected solid angle seen
// from the shading point (heavier zones get more rays, as Cook prescribes) and a jittered
// point inside it. Sphere lights are sampled uniformly in the cone they subtend.
//
// Lights whose surface is also scene geometry (area and sphere lights, except the triangles of
// moving meshes, which are sampled where they are at shutter open) give the density of the
// direction they sampled, and `pdf` gives it again for a direction a BSDF-sampled ray found the
// light along: the integrators weight the two strategies by multiple importance sampling.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "renderer/light_zones.h"
#include "renderer/util/math.h"

namespace tessera {

namespace v1 {
class Scene;
}
struct MaterialTable;
struct SceneObject;

struct LightSample {
  Vec3 point;          // on the light (or the light's position)
  Vec3 wi;             // unit, from the shading point towards the light
  float distance;      // to `point`
  Color contribution;  // Le * G / pdf: multiply by f * |cos| at the shading point
  float pdf = 0;       // density of `wi` over solid angle at the shading point; 0 for a delta light
};

class Light {
 public:
  virtual ~Light() = default;
  // `p` the shading point, `n` its normal (for zone weights; zero for none), `uZone` and `u`
  // stratified samples.
  virtual std::optional<LightSample> sample(const Vec3& p, const Vec3& n, float uZone,
                                            Vec2 u) const = 0;
  // The density over solid angle at `p` (normal `n`, as given to sample) with which sample()
  // picks the direction towards `q`, a point on the light that a ray from `p` reaches first;
  // zero where sample() gives nothing, and for delta lights.
  virtual float pdf(const Vec3& /*p*/, const Vec3& /*n*/, const Vec3& /*q*/) const { return 0; }
  // True when rays find this light's surface where sample() draws its points: BSDF sampling is
  // then a second strategy for its light, and the two are weighted by multiple importance.
  virtual bool foundByRays() const { return false; }
  // Total emitted power (W), for choosing among many lights.
  virtual float power() const = 0;
  // A cheap guess of the unoccluded irradiance (luminance) this light gives the point `p`
  // with normal `n`, for choosing one light among several; never exact, never negative.
  virtual float estimate(const Vec3& p, const Vec3& n) const = 0;
};

class PointLight final : public Light {
 public:
  PointLight(Vec3 position, Color intensity) : position_(position), intensity_(intensity) {}
  std::optional<LightSample> sample(const Vec3& p, const Vec3&, float, Vec2) const override;
  float power() const override { return 4 * kPi * luminance(intensity_); }
  float estimate(const Vec3& p, const Vec3& n) const override;

 private:
  Vec3 position_;
  Color intensity_;
};

class SpotLight final : public Light {
 public:
  SpotLight(Vec3 position, Vec3 direction, Color intensity, float coneDegrees,
            float falloffDegrees);
  std::optional<LightSample> sample(const Vec3& p, const Vec3&, float, Vec2) const override;
  float power() const override;
  float estimate(const Vec3& p, const Vec3& n) const override;

 private:
  Vec3 position_, axis_;
  Color intensity_;
  float cosInner_, cosOuter_;
};

// A planar shape with an area-preserving map from the unit square: rectangle, disk, triangle.
struct PlanarShape {
  enum class Kind { kRectangle, kDisk, kTriangle } kind;
  Vec3 a{0, 0, 0}, b{0, 0, 0},
      c{0, 0, 0};  // rectangle: corner, edge1, edge2; disk: centre, (unused); triangle: vertices
  Vec3 normal{0, 0, 1};  // unit, the emitting side
  float radius = 0;
  Vec3 diskU{1, 0, 0}, diskV{0, 1, 0};  // disk tangent axes
  float area = 0;
  Vec3 pointAt(Vec2 u) const;
  // The inverse of pointAt for a point on the shape, clamped to the unit square.
  Vec2 unitSquareOf(const Vec3& q) const;
};

// The parallelogram that two triangles sharing an edge make, when they make one (same facing,
// the fourth corner where the parallelogram puts it, within 1e-5 of the longest edge).
std::optional<PlanarShape> parallelogramOf(const PlanarShape& first, const PlanarShape& second);

// The area lights a mesh's emissive triangles make (moving meshes at shutter open): one per
// triangle, or one parallelogram for two consecutive triangles of one material that form it.
struct MeshEmitter {
  PlanarShape shape;
  int material = 0;
  int triangles = 1;      // 1, or 2 for a parallelogram
  int firstTriangle = 0;  // the mesh's triangle (the first of the two for a parallelogram)
};
std::vector<MeshEmitter> meshEmitters(const SceneObject& mesh, const MaterialTable& materials);

// A scene sphere that does not move and emits: the renderer samples it as a sphere light.
bool emissiveStaticSphere(const SceneObject& object, const MaterialTable& materials);

class AreaLight final : public Light {
 public:
  // `zones` is rounded to a square grid over the shape's unit square. `foundByRays`: false when
  // the scene's geometry of the light is elsewhere (a moving mesh's triangle at shutter open).
  AreaLight(PlanarShape shape, Color radiance, bool twoSided, int zones, bool foundByRays = true);
  std::optional<LightSample> sample(const Vec3& p, const Vec3& n, float uZone,
                                    Vec2 u) const override;
  float pdf(const Vec3& p, const Vec3& n, const Vec3& q) const override;
  bool foundByRays() const override { return foundByRays_; }
  float power() const override;
  float estimate(const Vec3& p, const Vec3& n) const override;
  const PlanarShape& shape() const { return shape_; }

 private:
  // Cosine at the light towards `p` along the unit `wi` (from p to the light), or <= 0 when
  // the light does not emit that way.
  float emittingCosine(const Vec3& wi) const;

  PlanarShape shape_;
  Color radiance_;
  bool twoSided_;
  bool foundByRays_;
  int grid_;
  LightZones zones_;
};

class SphereLight final : public Light {
 public:
  SphereLight(Vec3 centre, float radius, Color radiance)
      : centre_(centre), radius_(radius), radiance_(radiance) {}
  std::optional<LightSample> sample(const Vec3& p, const Vec3& n, float uZone,
                                    Vec2 u) const override;
  float pdf(const Vec3& p, const Vec3& n, const Vec3& q) const override;
  bool foundByRays() const override { return true; }
  float power() const override { return luminance(radiance_) * kPi * 4 * kPi * radius_ * radius_; }
  float estimate(const Vec3& p, const Vec3& n) const override;

 private:
  // The cone the sphere subtends from a point at squared distance `dist2` from its centre, and
  // the uniform density over it; none from within (or on) the sphere.
  struct Cone {
    float cosMax = 1;
    float pdf = 0;
  };
  std::optional<Cone> coneSeenFrom(float dist2) const;

  Vec3 centre_;
  float radius_;
  Color radiance_;
};

// The scene's lights, made once per frame. Area lights are also visible geometry: their
// emitter materials and objects are appended to `materials` and `objects`, and the emissive
// triangles of the meshes already in `objects` become triangle lights.
struct SceneLights {
  std::vector<std::unique_ptr<Light>> lights;
  std::vector<float> powerCdf;  // cumulative power, for choosing one light among many
  int pointLights = 0;          // point and spot
  int areaLights = 0;           // rectangles, disks, spheres and emissive triangles
  // Per object, per primitive (triangle; the one primitive of a sphere or disk): the index in
  // `lights` of the light that samples it, or -1 (not an emitter, or not found by rays).
  std::vector<std::vector<int>> lightOfPrimitive;
  int lightAt(int object, int primitive) const;
};
SceneLights makeLights(const v1::Scene& scene, uint32_t defaultZones, MaterialTable& materials,
                       std::vector<SceneObject>& objects);

}  // namespace tessera
