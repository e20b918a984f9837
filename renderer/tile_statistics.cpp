#include "renderer/tile_statistics.h"

#include <algorithm>
#include <stdexcept>

namespace tessera {

TileStatistics tileStatistics(const std::vector<PixelSums>& pixels, int width, int height) {
  if (width < 0 || height < 0 || pixels.size() != static_cast<size_t>(width) * height)
    throw std::invalid_argument("tile statistics: pixel count does not match the tile");
  std::vector<double> means(pixels.size() * 3);
  for (size_t i = 0; i < pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      means[3 * i + c] = pixels[i].count ? pixels[i].sum[c] / pixels[i].count : 0;
  TileStatistics statistics;
  statistics.pixels = pixels.size();
  double total = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const PixelSums& p = pixels[static_cast<size_t>(y) * width + x];
      statistics.samples += p.count;
      if (p.count < 2) {
        ++statistics.pixelsWithoutEstimate;
        continue;
      }
      const double n = p.count;
      double pixelTotal = 0;
      for (int c = 0; c < 3; ++c) {
        double around[9];
        int k = 0;
        for (int ny = std::max(0, y - 1); ny <= std::min(height - 1, y + 1); ++ny)
          for (int nx = std::max(0, x - 1); nx <= std::min(width - 1, x + 1); ++nx)
            around[k++] = means[3 * (static_cast<size_t>(ny) * width + nx) + c];
        double reference = 0;
        for (int j = 0; j < k; ++j) reference += around[j];
        reference /= k;
        const double mean = p.sum[c] / n;
        const double variance = std::max(0.0, (p.sumSquares[c] - p.sum[c] * mean) / (n - 1));
        pixelTotal += (variance / n) / (reference * reference + kRelativeErrorEpsilon);
      }
      total += pixelTotal / 3;
    }
  const uint64_t estimated = statistics.pixels - statistics.pixelsWithoutEstimate;
  statistics.relativeError = estimated ? total / static_cast<double>(estimated) : 0;
  return statistics;
}

}  // namespace tessera
