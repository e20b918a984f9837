#include "renderer/textures/texture_mapping.h"

#include <cmath>

namespace tessera::textures {
namespace {

// Solves [a b; b c] (du, dv) = (dPdu.d, dPdv.d) for the tangent-plane coordinates of d.
Imath::V2f tangentCoordinates(const Imath::V3f& dPdu, const Imath::V3f& dPdv, const Imath::V3f& d) {
  const double a = dPdu.dot(dPdu), b = dPdu.dot(dPdv), c = dPdv.dot(dPdv);
  const double det = a * c - b * b;
  if (!(std::fabs(det) > 1e-20 * (a * c + 1e-30))) return {0.0f, 0.0f};
  const double ru = dPdu.dot(d), rv = dPdv.dot(d);
  return {static_cast<float>((c * ru - b * rv) / det), static_cast<float>((a * rv - b * ru) / det)};
}

}  // namespace

TextureCoordinates toTextureCoordinates(const SurfaceParameterization& surface,
                                        const LinearTextureMap& linearMap, const Imath::V3f& dPdx,
                                        const Imath::V3f& dPdy) {
  TextureCoordinates result;
  result.st = linearMap.toTexture(surface.uv);
  // P(s, t) = P(u(s), v(t)): the chain rule scales each tangent by the linear map's slope.
  result.dPds = surface.dPdu * linearMap.uScale;
  result.dPdt = surface.dPdv * linearMap.vScale;
  const Imath::V2f dx = tangentCoordinates(surface.dPdu, surface.dPdv, dPdx);
  const Imath::V2f dy = tangentCoordinates(surface.dPdu, surface.dPdv, dPdy);
  result.footprint = {dx.x / linearMap.uScale, dx.y / linearMap.vScale, dy.x / linearMap.uScale,
                      dy.y / linearMap.vScale};
  return result;
}

}  // namespace tessera::textures
