#include "renderer/materials.h"

#include <fmt/format.h>

#include "renderer/util/sampling.h"

namespace tessera {
namespace {
Color toColor(const v1::Rgb& c) {
  return Color(static_cast<float>(c.r()), static_cast<float>(c.g()), static_cast<float>(c.b()));
}
}  // namespace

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
  float opaque = 1.0f - m.coverage;
  m.diffuse *= opaque;
  m.specular *= opaque;
  float worst = std::max(
      {m.diffuse.x + m.specular.x, m.diffuse.y + m.specular.y, m.diffuse.z + m.specular.z});
  if (worst > opaque && worst > 0) {
    float s = opaque / worst;
    m.diffuse *= s;
    m.specular *= s;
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

Bsdf::Bsdf(const Material& m, const Vec3& ns, const Vec3& ng, bool frontFace)
    : m_(m), frontFace_(frontFace) {
  // Orient both normals to the side the ray came from.
  ns_ = frontFace ? ns : -ns;
  ng_ = frontFace ? ng : -ng;
  phong_ = !isBlack(m.specular) && !m.specularIsMirror();
  hasNee_ = m.hasDiffuse() || phong_;
}

Bsdf::LobeProbabilities Bsdf::probabilities(LobeSet lobes) const {
  LobeProbabilities p;
  p.diffuse = lobes == LobeSet::kAll ? luminance(m_.diffuse) : 0.0f;
  p.specular = luminance(m_.specular);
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
  if (withDiffuse) f += m_.diffuse * kInvPi;
  if (phong_) {
    float cosA = wi.dot(reflect(wo, ns_));
    if (cosA > 0)
      f += m_.specular * ((m_.shininess + 2.0f) * 0.5f * kInvPi * std::pow(cosA, m_.shininess));
  }
  return f * cosI;
}

Color Bsdf::evalNee(const Vec3& wo, const Vec3& wi) const {
  return evalLobes(wo, wi, true);
}

float Bsdf::pdf(const Vec3& wo, const Vec3& wi, LobeSet lobes) const {
  LobeProbabilities p = probabilities(lobes);
  float density = 0;
  float cosI = wi.dot(ns_);
  if (p.diffuse > 0 && cosI > 0) density += p.diffuse * cosI * kInvPi;
  if (phong_ && p.specular > 0)
    density += p.specular * phongLobePdf(wi.dot(reflect(wo, ns_)), m_.shininess);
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
    return BsdfSample{dir, m_.specular / p.specular, true, false};
  }
  // A non-delta lobe: diffuse or Phong; the weight uses the mixture density of both.
  Vec3 dir;
  if (uLobe < p.dielectric + p.specular) {
    Frame frame = Frame::fromNormal(reflect(wo, ns_));
    dir = frame.toWorld(samplePhongLobe(u, m_.shininess));
  } else {
    Frame frame = Frame::fromNormal(ns_);
    dir = frame.toWorld(sampleCosineHemisphere(u));
  }
  float density = pdf(wo, dir, lobes);
  if (density <= 0) return std::nullopt;
  Color f = evalLobes(wo, dir, lobes == LobeSet::kAll);
  if (isBlack(f)) return std::nullopt;
  return BsdfSample{dir, f / density, false, false};
}

}  // namespace tessera
