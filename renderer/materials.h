#pragma once
// Materials and their BSDFs: Lambertian diffuse, energy-conserving normalised Phong gloss
// (the seed's distributed reflection about R), perfect mirror, and a dielectric interface
// (Snell + Fresnel) whose refraction may be spread by a Phong lobe about T (translucency).
#include <optional>
#include <string>

#include "renderer/textures/anisotropic_gloss_lobe.h"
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
  // Factor makeMaterial applied to diffuse (opacity and energy scaling), so a procedural colour
  // that replaces `diffuse` is scaled the same way.
  float diffuseScale = 1;
  // Index of the material's surface detail (textures, bumps, anisotropic gloss) in its
  // PreparedFrame, or -1: untextured materials shade with their constants, at no extra cost.
  int surfaceDetail = -1;

  bool isEmissive() const { return !isBlack(emission); }
  bool isDielectric() const { return coverage > 0; }
  bool hasDiffuse() const { return !isBlack(diffuse); }
  bool specularIsMirror() const { return mirror || shininess >= kMirrorExponent; }
  bool hasSurfaceDetail() const { return surfaceDetail >= 0; }
};

// What textures make of a material at one surface point; replaces the material's constants
// in the BSDF. The shading normal is passed to the Bsdf separately.
struct SurfaceShading {
  Color diffuse{0, 0, 0};
  Color specular{0, 0, 0};
  float shininess = 0;
  Vec3 shadingNormal{0, 0, 1};
  // Set when an anisotropic lobe replaces the Phong lobe; `grain` orients its tangent frame.
  std::optional<textures::AnisotropicGlossParameters> anisotropic;
  Vec3 grain{1, 0, 0};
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
  float pdf = 0;     // density of wi for non-specular samples (for multiple importance sampling)
};

// Next-event estimation's f * |cos|, split so an integrator that never samples the diffuse
// lobe can give it full weight while the glossy part shares its directions with BSDF sampling.
struct NeeValue {
  Color diffuse{0, 0, 0};
  Color glossy{0, 0, 0};
  Color total() const { return diffuse + glossy; }
};

// Which lobes sampling may choose. The distributed integrator follows only specular, glossy
// and transmission lobes (diffuse interreflection comes from radiosity or is not modelled).
enum class LobeSet { kAll, kNonDiffuse };

// A BSDF at one surface point, in a frame around the shading normal.
class Bsdf {
 public:
  // `ns` is the shading normal and `ng` the geometric normal, both unit and on the same side;
  // `frontFace` says whether the incoming ray arrived on the side they point to.
  // `shading`, when given, replaces the material's diffuse, specular and shininess (textures)
  // and may swap the Phong lobe for an anisotropic one.
  Bsdf(const Material& m, const Vec3& ns, const Vec3& ng, bool frontFace,
       const SurfaceShading* shading = nullptr);

  // f(wo, wi) * |cos(theta_i)| of the lobes lit by next-event estimation (diffuse, gloss).
  Color evalNee(const Vec3& wo, const Vec3& wi) const;
  NeeValue evalNeeParts(const Vec3& wo, const Vec3& wi) const;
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
  // pdf() with the lobes' probabilities already worked out (sample() has them).
  float pdf(const Vec3& wo, const Vec3& wi, const LobeProbabilities& p) const;
  Color evalLobes(const Vec3& wo, const Vec3& wi, bool withDiffuse) const;
  NeeValue evalParts(const Vec3& wo, const Vec3& wi) const;

  const Material& m_;
  Color diffuse_, specular_;  // the material's, or the textures' at this point
  float shininess_;
  Vec3 ns_, ng_;  // oriented towards the side wo is on
  bool frontFace_;
  bool hasNee_;
  bool phong_;  // a sampled gloss lobe: normalised Phong, or the anisotropic lobe below
  std::optional<textures::AnisotropicGlossLobe> anisotropic_;
};

// Unpolarised Fresnel reflectance of a dielectric; cosI > 0, eta = n_incident / n_transmitted.
float fresnelDielectric(float cosI, float eta);

}  // namespace tessera
