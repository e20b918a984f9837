#pragma once
// One row of the form-factor matrix: F_ij from shooter i to every patch j (the fraction of the
// power leaving i that arrives at j), plus the fraction that reaches no patch front (escapes the
// scene or is absorbed by the back of a one-sided patch). Values are rounded to float so a row is
// the same bytes whether it was cached or recomputed.
#include <vector>

namespace tessera::radiosity {

struct FormFactorRow {
  std::vector<float> toPatch;  // F_ij, indexed by receiving patch j
  double escaped = 0.0;        // 1 - sum_j F_ij for the hemicube; estimated for ray casting
};

}  // namespace tessera::radiosity
