#include "renderer/textures/texture_mapping_factory.h"

#include <fmt/format.h>

#include "renderer/textures/cylindrical_mapping.h"
#include "renderer/textures/planar_mapping.h"
#include "renderer/textures/spherical_mapping.h"
#include "renderer/textures/texture_error.h"

namespace tessera::textures {

std::unique_ptr<TextureMapping> makeTextureMapping(const MappingParameters& p,
                                                   const std::string& owner) {
  if (p.linear.uScale == 0.0f || p.linear.vScale == 0.0f)
    throw TextureError(fmt::format("{}: mapping u_scale and v_scale must not be 0, got {} and {}",
                                   owner, p.linear.uScale, p.linear.vScale));
  if (p.kind == MappingKind::kUv) return nullptr;
  MappingFrame frame;
  try {
    frame = MappingFrame::fromAxis(p.origin, p.axis, p.reference);
  } catch (const TextureError& e) {
    throw TextureError(fmt::format("{}: {}", owner, e.what()));
  }
  if (p.kind == MappingKind::kPlanar) return std::make_unique<PlanarMapping>(frame);
  if (!(p.radius > 0.0f))
    throw TextureError(fmt::format("{}: mapping radius must be > 0, got {}", owner, p.radius));
  if (p.kind == MappingKind::kCylindrical)
    return std::make_unique<CylindricalMapping>(frame, p.radius);
  return std::make_unique<SphericalMapping>(frame, p.radius);
}

}  // namespace tessera::textures
