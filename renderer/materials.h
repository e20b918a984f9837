#pragma once
// Materials and their BSDFs: Lambertian diffuse, energy-conserving normalised Phong gloss
// (the seed's distributed reflection about R), perfect mirror, and a dielectric interface
// (Snell + Fresnel) whose refraction may be spread by a Phong lobe about T (translucency).
#include <optional>
#include <string>

#include "renderer/util/math.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

// At or above this Phong exponent the specular lobe is treated as a perfect mirror.
inline constexpr float kMirrorExponent = 1e5f;

struct Material {
  std::string name;
  Color diffuse{0, 0, 0};   // effective, after energy scaling
  Color specular{0, 0, 0};  // effective, after energy scaling
  float shininess = 0;
  bool mirror = false;
  Color transmission{0, 0, 0};  // dielectric lobe transmittance (zero: opaque)
  float coverage = 0;           // weight of the dielectric lobe (max of transmission)
  float ior = 1.5f;
  float transmissionGloss = 0;
  Color emission{0, 0, 0};  // radiance
  bool twoSided = false;

  bool isEmissive() const { return !isBlack(emission); }
  bool isDielectric() const { return coverage > 0; }
  bool hasDiffuse() const { return !isBlack(diffuse); }
  bool specularIsMirror() const { return mirror || shininess >= kMirrorExponent; }
};

// Converts and makes energy-conserving: the opaque part is scaled by (1 - coverage) and
// diffuse + specular is scaled down where it exceeds 1 in any channel. `warning`, when
// non-null, receives a note if anything was scaled.
Material makeMaterial(const v1::Material& proto, std::string* warning = nullptr);

// One sampled continuation direction.
struct BsdfSample {
  Vec3 wi;
  Color weight;      // f * |cos| / pdf, lobe selection included
  bool specular;     // a delta or sampled-only lobe: emission seen along wi counts
  bool transmitted;  // wi is on the other side of the surface
};

// Which lobes sampling may choose. The distributed integrator follows only specular, glossy
// and transmission lobes (diffuse interreflection comes from radiosity or is not modelled).
enum class LobeSet { kAll, kNonDiffuse };

// A BSDF at one surface point, in a frame around the shading normal.
class Bsdf {
 public:
  // `ns` is the shading normal and `ng` the geometric normal, both unit and on the same side;
  // `frontFace` says whether the incoming ray arrived on the side they point to.
  Bsdf(const Material& m, const Vec3& ns, const Vec3& ng, bool frontFace);

  // f(wo, wi) * |cos(theta_i)| of the lobes lit by next-event estimation (diffuse, Phong).
  Color evalNee(const Vec3& wo, const Vec3& wi) const;
  bool hasNeeLobes() const { return hasNee_; }
  // Density over the sphere of the non-delta lobes' sampling (lobe choice included).
  float pdf(const Vec3& wo, const Vec3& wi, LobeSet lobes = LobeSet::kAll) const;
  std::optional<BsdfSample> sample(const Vec3& wo, float uLobe, Vec2 u,
                                   LobeSet lobes = LobeSet::kAll) const;

 private:
  struct LobeProbabilities {
    float diffuse = 0, specular = 0, dielectric = 0;
  };
  LobeProbabilities probabilities(LobeSet lobes) const;
  Color evalLobes(const Vec3& wo, const Vec3& wi, bool withDiffuse) const;

  const Material& m_;
  Vec3 ns_, ng_;  // oriented towards the side wo is on
  bool frontFace_;
  bool hasNee_;
  bool phong_;
};

// Unpolarised Fresnel reflectance of a dielectric; cosI > 0, eta = n_incident / n_transmitted.
float fresnelDielectric(float cosI, float eta);

}  // namespace tessera
