#include "renderer/surface_shading.h"

#include "renderer/textures/bump_mapping.h"
#include "renderer/textures/grain_field.h"
#include "renderer/textures/normal_map.h"
#include "renderer/textures/texture_mappings.h"

namespace tessera {
namespace {

Vec3 directionToWorld(const SceneObject& o, const Vec3& d) {
  Vec3 out;
  o.steps[0].multDirMatrix(d, out);
  return out;
}

// The hit in the object's own space (solid textures and projections are defined there).
Vec3 objectPoint(const SceneObject& o, const SurfaceHit& hit) {
  if (o.moving) return hit.objectP;
  Vec3 out;
  o.worldToObject.multVecMatrix(hit.p, out);
  return out;
}

textures::SurfaceParameterization triangleParameters(const SceneObject& o, const SurfaceHit& hit) {
  const auto& mesh = o.mesh;
  textures::UvTriangle tri;
  for (int k = 0; k < 3; ++k) {
    uint32_t i = mesh.indices[3 * hit.primitive + k];
    tri.positions[k] = o.moving ? directionToWorld(o, mesh.positions[i]) : mesh.positions[i];
    // OBJ vt has v up; images have t down.
    tri.uvs[k] = mesh.uvs.empty() ? Vec2(k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f)
                                  : textures::objTextureCoordinates(mesh.uvs[i]);
  }
  return textures::parameterizeTriangle(tri, hit.barycentric.x, hit.barycentric.y);
}

textures::SurfaceParameterization sphereParameters(const SceneObject& o, const SurfaceHit& hit) {
  // hit.uv = (0.5 + atan2(n.z, n.x) / 2 pi, acos(n.y) / pi): differentiate P = c + r n.
  const Vec3& n = hit.ng;
  const float r = o.radius;
  const float sinTheta = std::max(1e-6f, std::sqrt(std::max(0.0f, 1.0f - n.y * n.y)));
  textures::SurfaceParameterization s;
  s.uv = hit.uv;
  s.dPdu = Vec3(-n.z, 0.0f, n.x) * (2.0f * kPi * r);
  s.dPdv = Vec3(n.y * n.x / sinTheta, -sinTheta, n.y * n.z / sinTheta) * (kPi * r);
  return s;
}

}  // namespace

textures::SurfaceParameterization surfaceParameters(const PreparedFrame& frame,
                                                    const SurfaceHit& hit,
                                                    const SurfaceDetail& detail) {
  const auto& o = frame.objects()[hit.object];
  if (detail.mapping) {
    textures::SurfaceParameterization s = detail.mapping->parameterize(objectPoint(o, hit));
    s.dPdu = directionToWorld(o, s.dPdu);
    s.dPdv = directionToWorld(o, s.dPdv);
    return s;
  }
  switch (o.kind) {
    case SceneObject::Kind::kMesh:
      return triangleParameters(o, hit);
    case SceneObject::Kind::kSphere:
      return sphereParameters(o, hit);
    case SceneObject::Kind::kDisk: {
      Frame f = Frame::fromNormal(hit.ng);
      return {hit.uv, f.t * o.radius, f.b * o.radius};
    }
  }
  return {};
}

SurfaceShading shadeSurface(const PreparedFrame& frame, const SurfaceHit& hit,
                            const std::optional<textures::SurfaceDifferential>& footprint) {
  const Material& m = *hit.material;
  const SurfaceDetail& d = frame.surfaceDetail(m.surfaceDetail);
  const auto& o = frame.objects()[hit.object];
  SurfaceShading out;
  out.diffuse = m.diffuse;
  out.specular = m.specular;
  out.shininess = m.shininess;
  out.shadingNormal = hit.ns;

  const textures::SurfaceParameterization surface = surfaceParameters(frame, hit, d);
  const Vec3 zero(0, 0, 0);
  const textures::TextureCoordinates tc = textures::toTextureCoordinates(
      surface, d.linear, footprint ? footprint->dPdx : zero, footprint ? footprint->dPdy : zero);
  const textures::TextureFootprint& fp = tc.footprint;
  const bool needsObjectPoint =
      d.procedural || d.proceduralBump ||
      (d.anisotropic && d.grainSource == v1::AnisotropicGloss::GRAIN_RADIAL);
  const Vec3 pObj = needsObjectPoint ? objectPoint(o, hit) : zero;
  const textures::ImageTextures* images = frame.imageTextures();

  if (d.procedural)
    out.diffuse = d.procedural->color(pObj, tc.st, fp) * m.diffuseScale;
  else if (d.diffuseMap.valid())
    out.diffuse = images->lookupColor(d.diffuseMap, tc.st, fp) * m.diffuse;
  if (d.specularMap.valid())
    out.specular = images->lookupColor(d.specularMap, tc.st, fp) * m.specular;
  if (d.shininessMap.valid())
    out.shininess = std::max(0.0f, images->lookupScalar(d.shininessMap, tc.st, fp) * m.shininess);

  Vec3 n = hit.ns;
  if (d.hasBump()) {
    // Finite differences at the footprint's scale filter the bumps as they are seen.
    const float ds = 0.5f * (std::fabs(fp.dsdx) + std::fabs(fp.dsdy));
    const float dt = 0.5f * (std::fabs(fp.dtdx) + std::fabs(fp.dtdy));
    textures::HeightGradient g;
    if (d.bumpMap.valid()) {
      const float minStep = 0.5f / std::max(1, images->width(d.bumpMap));
      g = textures::heightGradient(
          [&](float s, float t) { return images->lookupScalar(d.bumpMap, Vec2(s, t), fp); },
          tc.st.x, tc.st.y, ds, dt, minStep);
    } else {
      // The solid height field lives in object space: step along the object-space tangents.
      Vec3 dPdsObj, dPdtObj;
      o.worldToObject.multDirMatrix(tc.dPds, dPdsObj);
      o.worldToObject.multDirMatrix(tc.dPdt, dPdtObj);
      g = textures::solidHeightGradient(
          [&](const Vec3& p) { return d.proceduralBump->weight(p, tc.st, fp); }, pObj, dPdsObj,
          dPdtObj, ds, dt);
    }
    g.du *= d.bumpScale;
    g.dv *= d.bumpScale;
    n = textures::bumpNormal(n, tc.dPds, tc.dPdt, g);
  }
  if (d.normalMap.valid()) {
    Color texel = images->lookupColor(d.normalMap, tc.st, fp);
    n = textures::applyNormalMap(texel, textures::TangentFrame::fromNormalAndGrain(n, tc.dPds));
  }
  // A perturbed normal must stay on the geometric normal's side, or shading would see the
  // surface from behind.
  if (n.dot(hit.ng) > 0 && std::isfinite(n.x)) out.shadingNormal = n;

  if (d.anisotropic) {
    out.anisotropic = d.anisotropic;
    switch (d.grainSource) {
      case v1::AnisotropicGloss::GRAIN_TEXTURE_V:
        out.grain = tc.dPdt;
        break;
      case v1::AnisotropicGloss::GRAIN_RADIAL:
        out.grain = directionToWorld(o, textures::radialGrain(pObj, d.grainCenter, Vec3(0, 0, 1)));
        break;
      case v1::AnisotropicGloss::GRAIN_DIRECTION:
        out.grain = directionToWorld(o, d.grainDirection);
        break;
      default:
        out.grain = tc.dPds;
    }
    // The lobe's Fresnel reflectance must stay a reflectance whatever the map says.
    for (int c = 0; c < 3; ++c) out.specular[c] = std::clamp(out.specular[c], 0.0f, 1.0f);
  }
  return out;
}

}  // namespace tessera
