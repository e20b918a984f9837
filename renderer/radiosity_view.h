#pragma once
// What the hybrid and radiosity integrators need from a radiosity solution: the diffuse light
// at a surface point, interpolated over the patch mesh. Implemented by the radiosity bridge.
#include "renderer/util/math.h"

namespace tessera {

struct SurfaceHit;

class RadiositySolutionView {
 public:
  virtual ~RadiositySolutionView() = default;
  // Total outgoing radiance B / pi at the hit (for the `radiosity` integrator).
  virtual Color radiance(const SurfaceHit& hit) const = 0;
  // Incident indirect irradiance (W/m^2) at the hit, without the light that arrives directly
  // from the emitters (the ray tracer adds that), so nothing is counted twice.
  virtual Color indirectIrradiance(const SurfaceHit& hit) const = 0;
};

}  // namespace tessera
