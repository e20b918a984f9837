#pragma once
// The rule that keeps Inf out of every EXR Tessera writes: non-finite values become 0 (counted);
// with half pixels, a value beyond half range (|v| > 65504) either switches the whole file to
// float (with a warning) or is clamped to +-65504 when clampToHalf is set.
#include <cstddef>
#include <span>
#include <string_view>

#include "renderer/image_io/exr_write_options.h"

namespace tessera {

inline constexpr float kHalfMax = 65504.0f;

// The pieces, for writers that see the values in parts (tiled_frame_writer.h).
size_t replaceNonFinite(std::span<float> values);  // returns how many were replaced by 0
size_t clampToHalfRange(std::span<float> values);  // returns how many were clamped
float maxAbsValue(std::span<const float> values);
void roundToHalf(std::span<float> values);

// Fixes `values` in place and returns what the file must store. `target` names the output in
// the warning. When the result is half, the values are rounded to half here, so that what the
// caller holds afterwards is exactly what a reader gets back.
ExrWriteReport fitValuesForExr(std::span<float> values, const ExrWriteOptions& options,
                               std::string_view target);

}  // namespace tessera
