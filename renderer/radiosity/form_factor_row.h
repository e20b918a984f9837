#pragma once
// One row of the form-factor matrix: F_ij from shooter i to every patch j (the fraction of the
// power leaving i that arrives at j), plus the fraction that reaches no patch front (escapes the
// scene or is absorbed by the back of a one-sided patch). Values are rounded to float so a row is
// the same bytes whether it was cached or recomputed.
#include <cstdint>
#include <vector>

namespace tessera::radiosity {

struct FormFactorRow {
  std::vector<float> toPatch;  // F_ij, indexed by receiving patch j
  double escaped = 0.0;        // 1 - sum_j F_ij for the hemicube; estimated for ray casting
  // The j with F_ij != 0, increasing (FormFactorRows fills it): a coarse hemicube sees a few
  // hundred of a thousand patches, and a shot only needs those.
  std::vector<uint32_t> seen;
};

}  // namespace tessera::radiosity
