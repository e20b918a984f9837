#pragma once
// tessera.v1.RadiositySettings (scene.proto, RenderSettings.radiosity) -> RadiositySettings.
// Header-only so that the radiosity library itself does not depend on the generated protobuf
// code; the renderer, which links tessera_proto, includes this. Unset optional fields keep the
// defaults of RadiositySettings; the result is validated (RadiosityError names the field).
#include <algorithm>
#include <cstdint>

#include "renderer/radiosity/radiosity_settings.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::radiosity {

inline RadiositySettings fromProto(const v1::RadiositySettings& proto) {
  RadiositySettings s;
  s.patchSize = proto.patch_size();
  s.method = proto.form_factor_method() == v1::RADIOSITY_FORM_FACTOR_RAY_CAST
                 ? FormFactorMethod::kRayCast
                 : FormFactorMethod::kHemicube;
  if (proto.has_hemicube_resolution())
    s.hemicubeResolution =
        static_cast<int>(std::min<uint32_t>(proto.hemicube_resolution(), 1u << 30));
  if (proto.has_ray_samples())
    s.raySamples = static_cast<int>(std::min<uint32_t>(proto.ray_samples(), 1u << 30));
  s.solver = proto.solver() == v1::RADIOSITY_SOLVER_GAUSS_SEIDEL ? RadiositySolver::kGaussSeidel
                                                                 : RadiositySolver::kProgressive;
  if (proto.has_shooting_threshold()) s.shootingThreshold = proto.shooting_threshold();
  if (proto.has_max_shots())
    s.maxShots = static_cast<int64_t>(std::min<uint64_t>(proto.max_shots(), uint64_t{1} << 62));
  if (proto.has_shooters_per_round())
    s.shootersPerRound = static_cast<int>(std::min<uint32_t>(proto.shooters_per_round(), 1u << 30));
  if (proto.has_tolerance()) s.tolerance = proto.tolerance();
  if (proto.has_max_iterations())
    s.maxIterations = static_cast<int>(std::min<uint32_t>(proto.max_iterations(), 1u << 30));
  if (proto.has_shooter_group())
    s.shooterGroup = static_cast<int>(std::min<uint32_t>(proto.shooter_group(), 1u << 30));
  s.hemicubeOrigins = proto.has_hemicube_origins()
                          ? static_cast<int>(std::min<uint32_t>(proto.hemicube_origins(), 1u << 30))
                          : std::max(1, std::min(4, s.hemicubeResolution / 2));
  validate(s);
  return s;
}

}  // namespace tessera::radiosity
