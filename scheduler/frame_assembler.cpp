#include "scheduler/frame_assembler.h"

#include <fmt/format.h>

#include <stdexcept>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/png_preview.h"
#include "renderer/image_io/tiled_frame_writer.h"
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
  const std::string relative =
      framePath(job.spec.output_pattern(), assembly.frame, job.frameCount() > 1);
  const std::filesystem::path target = outputRoot_ / relative;
  std::filesystem::create_directories(target.parent_path());
  TiledFrameSpec spec;
  spec.width = job.width;
  spec.height = job.height;
  spec.tileSize = job.tileSize;
  spec.channels = job.channels;
  spec.options = frameWriteOptions(job);
  // One tile in memory at a time; the writer aborts its partial file if anything throws.
  TiledFrameWriter writer(target, spec);
  for (const Task& tile : tiles) {
    if (tile.state != TaskState::Done)
      throw std::runtime_error(fmt::format("frame {} of job {}: tile task {} is not done",
                                           assembly.frame, job.id, tile.id));
    const ExrImage decoded = decodeExr(spool_.read(job.id, tile.id));
    writer.writeTile(decoded.image, {tile.x0, tile.y0});
  }
  writer.finish();
  if (job.spec.write_preview()) {
    // The preview is made from the file as written, so it shows exactly what was delivered.
    writePngPreview(outputRoot_ / previewPath(relative), readExrFile(target).image);
  }
  return relative;
}

}  // namespace tessera::scheduler
