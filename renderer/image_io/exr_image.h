#pragma once
// An ImageBuffer as OpenEXR places it: the buffer covers the data window, which starts at
// `origin` inside the display window (a tile keeps its place in the frame this way).
#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <string>
#include <vector>

#include "renderer/image_io/exr_write_options.h"
#include "renderer/util/image_buffer.h"

namespace tessera {

struct ExrImage {
  ImageBuffer image;
  Imath::V2i origin{0, 0};  // pixel position of image's (0, 0) in the display window
  Imath::Box2i displayWindow;
  ExrPixelType storedType = ExrPixelType::Half;  // Float when any channel is not half

  Imath::Box2i dataWindow() const {
    return Imath::Box2i(origin, origin + Imath::V2i(image.width - 1, image.height - 1));
  }
};

// What a reader accepts before allocating anything: a corrupt header must not make it allocate
// gigabytes. Counts are samples (pixels x channels).
struct ExrReadLimits {
  long long maxSamples = 1LL << 30;
  int maxChannels = 256;
};

// What a receiver knows a tile must be (the farm master: its task's rectangle, the job's
// channels and tile compression), so a header that differs is refused before OpenEXR allocates
// anything for it.
struct ExrTileExpectation {
  Imath::Box2i dataWindow;
  std::vector<std::string> channels;  // as a set: the order travels in an attribute
  ExrCompression compression = ExrCompression::Zip;
  bool halfAllowed = true;
  bool floatAllowed = true;
};

}  // namespace tessera
