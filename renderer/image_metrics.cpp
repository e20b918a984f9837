#include "renderer/image_metrics.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace tessera {

ImageError compareImages(const ImageBuffer& test, const ImageBuffer& reference,
                         double excludeAbove) {
  if (test.width != reference.width || test.height != reference.height)
    throw std::invalid_argument(fmt::format("image sizes differ: {}x{} against {}x{}", test.width,
                                            test.height, reference.width, reference.height));
  int tc[3], rc[3];
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    tc[c] = test.channelIndex(names[c]);
    rc[c] = reference.channelIndex(names[c]);
    if (tc[c] < 0 || rc[c] < 0)
      throw std::invalid_argument(fmt::format("channel {} is missing", names[c]));
  }
  ImageError e;
  double sumRel = 0, sumSq = 0, sumT = 0, sumR = 0;
  for (int y = 0; y < test.height; ++y) {
    for (int x = 0; x < test.width; ++x) {
      bool skip = false;
      for (int c = 0; c < 3; ++c)
        if (reference.at(x, y, rc[c]) >= excludeAbove) skip = true;
      if (skip) continue;
      ++e.pixels;
      for (int c = 0; c < 3; ++c) {
        double t = test.at(x, y, tc[c]), r = reference.at(x, y, rc[c]);
        double d = t - r;
        sumRel += d * d / (r * r + 0.01);
        sumSq += d * d;
        sumT += t;
        sumR += r;
        e.maxAbs = std::max(e.maxAbs, std::fabs(d));
      }
    }
  }
  double n = 3.0 * std::max<size_t>(e.pixels, 1);
  e.relMse = sumRel / n;
  e.rmse = std::sqrt(sumSq / n);
  e.meanTest = sumT / n;
  e.meanRef = sumR / n;
  return e;
}

}  // namespace tessera
