#include "renderer/image_io/half_range.h"

#include <Imath/half.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace tessera {

size_t replaceNonFinite(std::span<float> values) {
  size_t replaced = 0;
  for (float& v : values) {
    if (!std::isfinite(v)) {
      v = 0.0f;
      ++replaced;
    }
  }
  return replaced;
}

size_t clampToHalfRange(std::span<float> values) {
  size_t clamped = 0;
  for (float& v : values) {
    if (std::fabs(v) > kHalfMax) {
      v = std::clamp(v, -kHalfMax, kHalfMax);
      ++clamped;
    }
  }
  return clamped;
}

float maxAbsValue(std::span<const float> values) {
  float largest = 0.0f;
  for (float v : values) largest = std::max(largest, std::fabs(v));
  return largest;
}

void roundToHalf(std::span<float> values) {
  for (float& v : values) v = static_cast<float>(Imath::half(v));
}

ExrWriteReport fitValuesForExr(std::span<float> values, const ExrWriteOptions& options,
                               std::string_view target) {
  ExrWriteReport report;
  report.pixelType = options.pixelType;
  report.nonFiniteReplaced = replaceNonFinite(values);
  if (report.nonFiniteReplaced > 0)
    spdlog::warn("{}: {} non-finite values written as 0", target, report.nonFiniteReplaced);
  if (options.pixelType == ExrPixelType::Float) return report;

  if (options.clampToHalf) {
    report.valuesClamped = clampToHalfRange(values);
    if (report.valuesClamped > 0)
      spdlog::warn("{}: {} values beyond half range clamped to +-65504", target,
                   report.valuesClamped);
  } else if (float largest = maxAbsValue(values); largest > kHalfMax) {
    spdlog::warn("{}: value {} is beyond half range (65504); writing float pixels", target,
                 largest);
    report.pixelType = ExrPixelType::Float;
    report.switchedToFloat = true;
    return report;
  }
  roundToHalf(values);
  return report;
}

}  // namespace tessera
