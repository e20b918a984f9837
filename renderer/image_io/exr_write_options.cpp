#include "renderer/image_io/exr_write_options.h"

namespace tessera {

const char* toString(ExrPixelType type) {
  return type == ExrPixelType::Half ? "half" : "float";
}

const char* toString(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::Zip:
      return "zip";
    case ExrCompression::Piz:
      return "piz";
    case ExrCompression::None:
      return "none";
  }
  return "unknown";
}

}  // namespace tessera
