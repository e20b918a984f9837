#pragma once
// Scenes and files the surface-detail tests build on the fly: textured materials, environment
// maps written as small HDR/EXR or PNG images, and helpers to read regions of a render.
#include "tessera/v1/scene.pb.h"
// Protobuf's headers must come before OpenImageIO's, which leave bswap_32 defined in a way
// protobuf's port.h cannot use.

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "renderer/util/image_buffer.h"
#include "tests/support/scene_builders.h"
#include "tests/support/temp_directory.h"

namespace tessera::surface_testing {

using textures::testing::TempDirectory;

// Writes an RGB image whose texel (x, y) (y down from the top row) is rgb(x, y).
inline void writeRgbImage(const std::filesystem::path& file, int w, int h,
                          const std::function<void(int, int, float*)>& rgb, OIIO::TypeDesc format) {
  auto out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, 3, format);
  ASSERT_TRUE(out->open(file.string(), spec)) << out->geterror();
  std::vector<float> pixels(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rgb(x, y, &pixels[(static_cast<size_t>(y) * w + x) * 3]);
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
}

// Mean and standard deviation of channel c over the pixels of [x0, x1) x [y0, y1).
struct RegionStats {
  double mean = 0, stddev = 0;
  int count = 0;
};
inline RegionStats regionStats(const ImageBuffer& img, int c, int x0, int y0, int x1, int y1,
                               const std::function<bool(int, int)>& keep = {}) {
  RegionStats r;
  double sum = 0, sumSq = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      if (keep && !keep(x, y)) continue;
      double v = img.at(x, y, c);
      sum += v;
      sumSq += v * v;
      ++r.count;
    }
  if (r.count == 0) return r;
  r.mean = sum / r.count;
  r.stddev = std::sqrt(std::max(0.0, sumSq / r.count - r.mean * r.mean));
  return r;
}

}  // namespace tessera::surface_testing
