#include "scheduler/frame_assembler.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "scheduler/output_pattern.h"

namespace tessera::scheduler {
namespace {

ExrWriteOptions frameWriteOptions(const JobRecord& job) {
  const auto& output = job.spec.scene().render().output();
  ExrWriteOptions options;
  options.pixelType =
      output.pixel_type() == v1::PIXEL_FLOAT ? ExrPixelType::Float : ExrPixelType::Half;
  options.clampToHalf = output.clamp_to_half();
  options.compression = ExrCompression::Zip;
  return options;
}

}  // namespace

std::string FrameAssembler::assemble(const JobRecord& job, const Task& assembly,
                                     const std::vector<Task>& tiles) const {
  ImageBuffer frame(job.width, job.height, job.channels);
  const size_t channels = job.channels.size();
  for (const Task& tile : tiles) {
    if (tile.state != TaskState::Done)
      throw std::runtime_error(fmt::format("frame {} of job {}: tile task {} is not done",
                                           assembly.frame, job.id, tile.id));
    const ExrImage decoded = decodeExr(spool_.read(job.id, tile.id));
    for (int y = 0; y < tile.height(); ++y) {
      const float* source = &decoded.image.pixels[static_cast<size_t>(y) * tile.width() * channels];
      float* target = &frame.at(tile.x0, tile.y0 + y, 0);
      std::copy(source, source + static_cast<size_t>(tile.width()) * channels, target);
    }
  }
  const std::string relative =
      framePath(job.spec.output_pattern(), assembly.frame, job.frameCount() > 1);
  const std::filesystem::path target = outputRoot_ / relative;
  std::filesystem::create_directories(target.parent_path());
  writeExrFile(target, frame, frameWriteOptions(job));
  return relative;
}

}  // namespace tessera::scheduler
