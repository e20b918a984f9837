#pragma once
// The noise estimate a worker uploads with a tile: what the master's adaptive sampling decides
// from. It estimates `tessera compare`'s relMSE (mean over pixels and RGB of
// (t - r)^2 / (r^2 + 0.01), docs/ACCURACY.md) of the tile against a converged reference, taking
// the error of a pixel to be the variance of its mean (the sampler is unbiased):
//   relativeError = mean over pixels p and channels c of  (s_pc^2 / n_p) / (r_pc^2 + 0.01)
// with s^2 the unbiased sample variance and n the pixel's finite sample count. The reference r
// is unknown; it is taken as the mean of the means of the pixel and its (up to) eight
// neighbours in the tile, not the pixel's own mean: a pixel that caught a rare bright path (a
// firefly) has a mean far above r, and dividing by its own mean^2 calls it nearly noise-free
// (on the distributed-effects scene at 32 spp that under-estimated relMSE 2.7x; the median of
// the neighbours over-estimated it 3.4x, darkening the reference beside every bright edge; the
// mean is within 0.5x-1.3x at 8-64 spp, tests/renderer/sample_pass_test.cpp). Sample variance
// over n ignores the sampler's stratification, which lowers the true error of smooth pixels.
// Measuring what ACCURACY.md ranks images by means a target E set on the farm is the relMSE
// the frame should reach. Pixels with fewer than two finite samples have no variance estimate
// and are left out (`pixelsWithoutEstimate` counts them).
#include <cstdint>
#include <vector>

namespace tessera {

// compare's relMSE offset: keeps dark pixels from dominating the mean.
inline constexpr double kRelativeErrorEpsilon = 0.01;

struct TileStatistics {
  double relativeError = 0;  // the estimate above, over the pixels that have one
  uint64_t samples = 0;      // finite samples taken in the whole tile
  uint64_t pixels = 0;       // pixels of the tile
  uint64_t pixelsWithoutEstimate = 0;
};

// One pixel's samples: sums of the values and of their squares per RGB channel.
struct PixelSums {
  double sum[3] = {0, 0, 0};
  double sumSquares[3] = {0, 0, 0};
  uint32_t count = 0;
};

// The statistics of a width x height tile from its pixels' sums, row by row.
TileStatistics tileStatistics(const std::vector<PixelSums>& pixels, int width, int height);

}  // namespace tessera
