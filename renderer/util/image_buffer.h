#pragma once
// A float image with named channels, interleaved per pixel. This is what the renderer
// produces for a tile or a frame, what image_io encodes to EXR/PNG, and what the farm ships.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace tessera {

// Channel names follow OpenEXR conventions: "R","G","B","A", "Z", layers as "N.X", "albedo.R".
struct ImageBuffer {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;
  std::vector<float> pixels;  // (y * width + x) * channels.size() + c

  ImageBuffer() = default;
  ImageBuffer(int w, int h, std::vector<std::string> names)
      : width(w),
        height(h),
        channels(std::move(names)),
        pixels(static_cast<size_t>(w) * h * channels.size(), 0.0f) {}

  size_t channelCount() const { return channels.size(); }
  float& at(int x, int y, size_t c) {
    return pixels[(static_cast<size_t>(y) * width + x) * channels.size() + c];
  }
  float at(int x, int y, size_t c) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels.size() + c];
  }
  // Index of a channel by name, or -1.
  int channelIndex(const std::string& name) const {
    for (size_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace tessera
