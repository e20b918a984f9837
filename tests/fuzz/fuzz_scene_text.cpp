// Fuzz target: the scene parser (protobuf text format and JSON), its semantic checks, defaults
// and render limits. Bad input must end in SceneError, never a crash or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "renderer/render_limits.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // The first byte picks the syntax, so one corpus covers both.
  const bool json = (data[0] & 1) != 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const tessera::v1::Scene scene = tessera::parseScene(text, "fuzz", json);
    tessera::effectiveSettings(scene);
    tessera::findLimitViolation(scene, 1, 1, tessera::RenderLimits{}, "scene");
  } catch (const tessera::SceneError&) {
  }
  return 0;
}
