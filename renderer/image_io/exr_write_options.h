#pragma once
// How an ImageBuffer is stored in OpenEXR, and what the writer had to change to store it.
#include <cstddef>

namespace tessera {

enum class ExrPixelType { Half, Float };
enum class ExrCompression { Zip, Piz, None };

struct ExrWriteOptions {
  ExrPixelType pixelType = ExrPixelType::Half;
  // With half pixels: clamp values beyond +-65504 instead of switching the file to float.
  bool clampToHalf = false;
  ExrCompression compression = ExrCompression::Zip;
};

// What writing did to the values. The renderer drops non-finite samples, so any counted here
// point to a bug upstream; they are reported, never written.
struct ExrWriteReport {
  ExrPixelType pixelType = ExrPixelType::Half;  // the type actually stored
  bool switchedToFloat = false;                 // half was asked but a value did not fit
  size_t nonFiniteReplaced = 0;                 // NaN/Inf values written as 0
  size_t valuesClamped = 0;                     // values clamped to +-65504 (clampToHalf)
};

const char* toString(ExrPixelType type);
const char* toString(ExrCompression compression);

}  // namespace tessera
