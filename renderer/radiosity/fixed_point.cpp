#include "renderer/radiosity/fixed_point.h"

#include <fmt/format.h>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

void fixedOutOfRange(double x, int exponent) {
  throw RadiosityError(fmt::format(
      "shooting round: a contribution of {} is out of the fixed-point range of the round (its "
      "largest shot is about 2^{}); the form factors are not finite or far above 1",
      x, exponent));
}

FixedSum toFixed(double x, int exponent) {
  const double scaled = std::nearbyint(std::ldexp(x, kFixedFractionBits - exponent));
  if (!(std::fabs(scaled) < kFixedLimit)) fixedOutOfRange(x, exponent);
  return static_cast<FixedSum>(scaled);
}

double fromFixed(FixedSum v, int exponent) {
  return std::ldexp(static_cast<double>(v), exponent - kFixedFractionBits);
}

}  // namespace tessera::radiosity
