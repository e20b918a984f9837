#include "renderer/image_io/exr_output_settings.h"

namespace tessera {

ExrWriteOptions exrWriteOptions(const v1::OutputSettings& output) {
  ExrWriteOptions options;
  options.pixelType =
      output.pixel_type() == v1::PIXEL_FLOAT ? ExrPixelType::Float : ExrPixelType::Half;
  options.clampToHalf = output.clamp_to_half();
  options.compression = ExrCompression::Zip;
  return options;
}

}  // namespace tessera
