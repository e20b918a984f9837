#pragma once
// The interface the solvers use to get form factors, whichever way they are computed.
// Implementations are thread-safe and deterministic: a row depends only on the patch scene,
// the settings and the shooter, never on threads or on the order rows are asked for.
#include <memory>

#include "renderer/radiosity/form_factor_row.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/radiosity_settings.h"

namespace tessera::radiosity {

class FormFactorCalculator {
 public:
  virtual ~FormFactorCalculator() = default;
  // Fills `row` with F_shooter,j for all patches j (row.toPatch is resized to the patch count);
  // `shooter` is one of the mesh's shooter groups (a patch when ungrouped).
  virtual void computeRow(int shooter, FormFactorRow& row) const = 0;
};

// The implementation chosen by settings.method; keeps a reference to `scene`.
std::unique_ptr<FormFactorCalculator> makeFormFactorCalculator(const PatchScene& scene,
                                                               const RadiositySettings& settings);

}  // namespace tessera::radiosity
