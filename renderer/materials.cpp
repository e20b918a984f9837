#include "renderer/materials.h"

#include <fmt/format.h>

#include "renderer/proto_conversions.h"
#include "renderer/util/sampling.h"

namespace tessera {
Material makeMaterial(const v1::Material& proto, std::string* warning) {
  Material m;
  m.name = proto.name();
  m.diffuse = toColor(proto.diffuse());
  m.specular = toColor(proto.specular());
  m.shininess = static_cast<float>(proto.shininess());
  m.mirror = proto.mirror();
  m.transmission = toColor(proto.transmission());
  m.coverage = maxComponent(m.transmission);
  m.ior = proto.has_ior() ? static_cast<float>(proto.ior()) : 1.5f;
  m.transmissionGloss = static_cast<float>(proto.transmission_gloss());
  m.emission = toColor(proto.emission());
  m.twoSided = proto.two_sided();
  if (proto.procedural().kind() != v1::ProceduralTexture::PROCEDURAL_NONE) {
    // The procedural colour replaces `diffuse`: budget energy for its brighter colour.
    Color a = toColor(proto.procedural().color_a()), b = toColor(proto.procedural().color_b());
    m.diffuse = Color(std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z));
  }
  float opaque = 1.0f - m.coverage;
  m.diffuseScale = opaque;
  m.diffuse *= opaque;
  m.specular *= opaque;
  float worst = std::max(
      {m.diffuse.x + m.specular.x, m.diffuse.y + m.specular.y, m.diffuse.z + m.specular.z});
  if (worst > opaque && worst > 0) {
    float s = opaque / worst;
    m.diffuse *= s;
    m.specular *= s;
    m.diffuseScale *= s;
    if (warning)
      *warning =
          fmt::format("material '{}': diffuse + specular exceeds 1; scaled by {:.3f}", m.name, s);
  }
  return m;
}

float fresnelDielectric(float cosI, float eta) {
  cosI = std::clamp(cosI, 0.0f, 1.0f);
  float sin2T = eta * eta * (1.0f - cosI * cosI);
  if (sin2T >= 1.0f) return 1.0f;  // total internal reflection
  float cosT = std::sqrt(1.0f - sin2T);
  float rs = (eta * cosI - cosT) / (eta * cosI + cosT);
  float rp = (cosI - eta * cosT) / (cosI + eta * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

Bsdf::Bsdf(const Material& m, const Vec3& ns, const Vec3& ng, bool frontFace,
           const SurfaceShading* shading)
    : m_(m),
      diffuse_(shading ? shading->diffuse : m.diffuse),
      specular_(shading ? shading->specular : m.specular),
      shininess_(shading ? shading->shininess : m.shininess),
      frontFace_(frontFace) {
  // Orient both normals to the side the ray came from.
  ns_ = frontFace ? ns : -ns;
  ng_ = frontFace ? ng : -ng;
  if (shading && shading->anisotropic && !m.mirror && !isBlack(specular_)) {
    textures::AnisotropicGlossParameters p = *shading->anisotropic;
    p.specular = specular_;
    anisotropic_.emplace(p, textures::TangentFrame::fromNormalAndGrain(ns_, shading->grain));
  }
  bool mirrorLike = m.mirror || (!anisotropic_ && shininess_ >= kMirrorExponent);
  phong_ = !isBlack(specular_) && !mirrorLike;
  hasNee_ = !isBlack(diffuse_) || phong_;
}

Bsdf::LobeProbabilities Bsdf::probabilities(LobeSet lobes) const {
  LobeProbabilities p;
  p.diffuse = lobes == LobeSet::kAll ? luminance(diffuse_) : 0.0f;
  p.specular = luminance(specular_);
  p.dielectric = m_.coverage;
  float sum = p.diffuse + p.specular + p.dielectric;
  if (sum <= 0) return LobeProbabilities{};
  p.diffuse /= sum;
  p.specular /= sum;
  p.dielectric /= sum;
  return p;
}

Color Bsdf::evalLobes(const Vec3& wo, const Vec3& wi, bool withDiffuse) const {
  // Both directions must be on the side the ray came from, by the true (geometric) surface.
  if (wi.dot(ng_) <= 0 || wo.dot(ng_) <= 0) return Color(0, 0, 0);
  float cosI = wi.dot(ns_);
  if (cosI <= 0) return Color(0, 0, 0);
  Color f(0, 0, 0);
  if (withDiffuse) f += diffuse_ * kInvPi;
  if (anisotropic_) {
    f += anisotropic_->eval(wo, wi);
  } else if (phong_) {
    float cosA = wi.dot(reflect(wo, ns_));
    if (cosA > 0)
      f += specular_ * ((shininess_ + 2.0f) * 0.5f * kInvPi * std::pow(cosA, shininess_));
  }
  return f * cosI;
}

Color Bsdf::evalNee(const Vec3& wo, const Vec3& wi) const {
  return evalLobes(wo, wi, true);
}

NeeValue Bsdf::evalNeeParts(const Vec3& wo, const Vec3& wi) const {
  NeeValue v;
  v.diffuse = evalLobes(wo, wi, true);
  if (phong_) {
    v.glossy = evalLobes(wo, wi, false);
    v.diffuse -= v.glossy;
  }
  return v;
}

float Bsdf::pdf(const Vec3& wo, const Vec3& wi, LobeSet lobes) const {
  return pdf(wo, wi, probabilities(lobes));
}

float Bsdf::pdf(const Vec3& wo, const Vec3& wi, const LobeProbabilities& p) const {
  float density = 0;
  float cosI = wi.dot(ns_);
  if (p.diffuse > 0 && cosI > 0) density += p.diffuse * cosI * kInvPi;
  if (phong_ && p.specular > 0)
    density += p.specular * (anisotropic_ ? anisotropic_->pdf(wo, wi)
                                          : phongLobePdf(wi.dot(reflect(wo, ns_)), shininess_));
  return density;
}

std::optional<BsdfSample> Bsdf::sample(const Vec3& wo, float uLobe, Vec2 u, LobeSet lobes) const {
  LobeProbabilities p = probabilities(lobes);
  if (p.diffuse + p.specular + p.dielectric <= 0) return std::nullopt;
  if (uLobe < p.dielectric) {
    // Dielectric interface: reflect with probability F, else refract (optionally spread).
    float uF = uLobe / p.dielectric;
    float cosO = std::clamp(wo.dot(ns_), 0.0f, 1.0f);
    float eta = frontFace_ ? 1.0f / m_.ior : m_.ior;
    float F = fresnelDielectric(cosO, eta);
    Vec3 dir;
    bool transmit = uF >= F;
    if (!transmit) {
      dir = reflect(wo, ns_);
    } else {
      float sin2T = eta * eta * (1.0f - cosO * cosO);
      float cosT = std::sqrt(std::max(0.0f, 1.0f - sin2T));
      dir = (-wo) * eta + ns_ * (eta * cosO - cosT);
      dir = normalizedSafe(dir, -ns_);
    }
    if (m_.transmissionGloss > 0) {
      Frame frame = Frame::fromNormal(dir);
      dir = frame.toWorld(samplePhongLobe(u, m_.transmissionGloss));
    }
    // A spread direction that crossed to the wrong side is absorbed.
    if (transmit ? dir.dot(ng_) >= 0 : dir.dot(ng_) <= 0) return std::nullopt;
    Color w = transmit ? m_.transmission / p.dielectric : Color(m_.coverage / p.dielectric);
    return BsdfSample{dir, w, true, transmit};
  }
  if (!phong_ && p.specular > 0 && uLobe < p.dielectric + p.specular) {
    Vec3 dir = reflect(wo, ns_);
    if (dir.dot(ng_) <= 0) return std::nullopt;
    return BsdfSample{dir, specular_ / p.specular, true, false};
  }
  // A non-delta lobe: diffuse or Phong; the weight uses the mixture density of both.
  Vec3 dir;
  if (uLobe < p.dielectric + p.specular) {
    if (anisotropic_) {
      textures::LobeSample ls = anisotropic_->sample(wo, u.x, u.y);
      if (!(ls.pdf > 0)) return std::nullopt;
      dir = ls.wi;
    } else {
      Frame frame = Frame::fromNormal(reflect(wo, ns_));
      dir = frame.toWorld(samplePhongLobe(u, shininess_));
    }
  } else {
    Frame frame = Frame::fromNormal(ns_);
    dir = frame.toWorld(sampleCosineHemisphere(u));
  }
  float density = pdf(wo, dir, p);
  if (density <= 0) return std::nullopt;
  Color f = evalLobes(wo, dir, lobes == LobeSet::kAll);
  if (isBlack(f)) return std::nullopt;
  return BsdfSample{dir, f / density, false, false, density};
}

}  // namespace tessera
