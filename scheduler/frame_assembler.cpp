#include "scheduler/frame_assembler.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string_view>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/exr_output_settings.h"
#include "renderer/image_io/image_io_error.h"
#include "renderer/image_io/png_preview.h"
#include "renderer/image_io/tiled_frame_writer.h"
#include "renderer/util/confined_path.h"
#include "scheduler/output_pattern.h"
#include "scheduler/sample_pass_merge.h"

namespace tessera::scheduler {
namespace {

ExrWriteOptions frameWriteOptions(const JobRecord& job) {
  return exrWriteOptions(job.spec.scene().render().output());
}

// The temporary files of AtomicOutputPath (atomic_output_path.h) are "<name>.<pid>-<n><suffix>",
// with the suffixes the frame and preview writers pass: exr_file.cpp, tiled_frame_writer.cpp
// (".partial.exr" while tiles arrive, ".tmp.exr" while it recompresses), png_preview.cpp.
constexpr std::string_view kTemporarySuffixes[] = {".tmp", ".tmp.exr", ".tmp.png", ".partial.exr"};

// Whether `name` is a temporary of `finalName` made by a process other than this one.
bool isStaleTemporary(std::string_view name, const std::string& finalName) {
  if (!name.starts_with(finalName + ".")) return false;
  name.remove_prefix(finalName.size() + 1);
  auto takeNumber = [&name] {
    size_t digits = 0;
    while (digits < name.size() && name[digits] >= '0' && name[digits] <= '9') ++digits;
    const std::string_view number = name.substr(0, digits);
    name.remove_prefix(digits);
    return number;
  };
  const std::string_view pid = takeNumber();
  if (pid.empty() || pid == std::to_string(::getpid()) || !name.starts_with('-')) return false;
  name.remove_prefix(1);
  if (takeNumber().empty()) return false;
  return std::find(std::begin(kTemporarySuffixes), std::end(kTemporarySuffixes), name) !=
         std::end(kTemporarySuffixes);
}

// A master killed while writing `finalPath` left its temporaries beside it; only this master
// writes there, so those of other processes are dead.
void removeStaleTemporaries(const std::filesystem::path& finalPath) {
  const std::string finalName = finalPath.filename().string();
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(finalPath.parent_path(), error))
    if (isStaleTemporary(entry.path().filename().string(), finalName))
      std::filesystem::remove(entry.path(), error);
}

}  // namespace

std::vector<std::vector<Task>> samplePassesByTile(const std::vector<Task>& tiles) {
  std::vector<std::vector<Task>> groups;
  std::map<std::pair<int, int>, size_t> groupOf;
  for (const Task& tile : tiles) {
    auto [it, added] = groupOf.try_emplace({tile.x0, tile.y0}, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(tile);
  }
  for (auto& passes : groups)
    std::sort(passes.begin(), passes.end(),
              [](const Task& a, const Task& b) { return a.sampleStart < b.sampleStart; });
  return groups;
}

std::string FrameAssembler::assemble(const JobRecord& job, const Task& assembly,
                                     const std::vector<Task>& tiles) const {
  const std::string relative =
      framePath(job.spec.output_pattern(), assembly.frame, job.frameCount() > 1);
  const std::filesystem::path target =
      confinedOutputPath(outputRoot_, relative, "spec.output_pattern");
  removeStaleTemporaries(target);
  if (job.spec.write_preview()) removeStaleTemporaries(outputRoot_ / previewPath(relative));
  TiledFrameSpec spec;
  spec.width = job.width;
  spec.height = job.height;
  spec.tileSize = job.tileSize;
  spec.channels = job.channels;
  spec.options = frameWriteOptions(job);
  // One tile in memory at a time; the writer aborts its partial file if anything throws.
  TiledFrameWriter writer(target, spec);
  std::vector<TaskId> redo;
  std::string firstProblem;
  for (const std::vector<Task>& passes : samplePassesByTile(tiles)) {
    // Every unusable tile is found in one pass, so they are all rendered again together.
    std::vector<ImageBuffer> images;
    std::vector<TilePass> weighted;
    images.reserve(passes.size());
    for (const Task& tile : passes) {
      if (tile.state != TaskState::Done)
        throw std::runtime_error(fmt::format("frame {} of job {}: tile task {} is not done",
                                             assembly.frame, job.id, tile.id));
      try {
        ExrImage decoded = decodeExr(spool_.read(job.id, tile.id));
        if (decoded.origin.x != tile.x0 || decoded.origin.y != tile.y0 ||
            decoded.image.width != tile.width() || decoded.image.height != tile.height())
          throw SpoolTileUnusable(tile.id,
                                  fmt::format("spooled tile of task {} is not its tile", tile.id));
        images.push_back(std::move(decoded.image));
        weighted.push_back({&images.back(), std::max(tile.sampleEnd - tile.sampleStart, 1u)});
      } catch (const SpoolTileUnusable& unusable) {
        if (redo.empty()) firstProblem = unusable.what();
        redo.push_back(tile.id);
      } catch (const ImageIoError& damaged) {
        if (redo.empty()) firstProblem = damaged.what();
        redo.push_back(tile.id);
      }
    }
    if (redo.empty())
      writer.writeTile(weighted.size() == 1 ? images.front() : mergeSamplePasses(weighted),
                       {passes.front().x0, passes.front().y0});
  }
  if (!redo.empty()) {
    writer.abort();
    throw TilesToRedo(redo,
                      fmt::format("frame {} of job {}: {} spooled tile(s) unusable, first: {}",
                                  assembly.frame, job.id, redo.size(), firstProblem));
  }
  writer.finish();
  if (job.spec.write_preview()) {
    // The preview is made from the file as written, so it shows exactly what was delivered; it
    // is read a strip at a time, so the frame is never held whole.
    writePngPreviewFromExr(confinedOutputPath(outputRoot_, previewPath(relative), "preview"),
                           target);
  }
  return relative;
}

}  // namespace tessera::scheduler
