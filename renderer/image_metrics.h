#pragma once
// Error measures between a test image and a reference (RGB channels).
#include "renderer/util/image_buffer.h"

namespace tessera {

struct ImageError {
  double relMse = 0;    // mean over pixels and channels of (t - r)^2 / (r^2 + 0.01)
  double rmse = 0;      // sqrt of the mean squared error
  double maxAbs = 0;    // largest absolute pixel error
  double meanTest = 0;  // mean value of the test image over the counted pixels
  double meanRef = 0;
  size_t pixels = 0;  // pixels counted
};

// Pixels where any reference channel is >= `excludeAbove` are left out (the Cycles reference's
// measure leaves out the light panel with 1.5). Throws std::invalid_argument on size mismatch
// or missing R, G, B channels.
ImageError compareImages(const ImageBuffer& test, const ImageBuffer& reference,
                         double excludeAbove = 1e30);

}  // namespace tessera
