#include "node/master/live_preview.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/png_preview.h"
#include "renderer/image_io/quantize.h"
#include "scheduler/frame_assembler.h"
#include "scheduler/sample_pass_merge.h"

namespace tessera::node {
namespace {

int channelIndex(const std::vector<std::string>& channels, const std::string& name) {
  auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : static_cast<int>(it - channels.begin());
}

// First output pixel whose centre maps into source column (or row) `source` or later.
int firstOutput(int source, double scale) {
  return static_cast<int>(std::ceil(source * scale - 0.5));
}

// The tile as the assembled frame will show it so far: its spooled passes merged by sample
// count, as the assembler merges them. A pass not spooled (any more), damaged, or not matching
// the tile's first usable pass is left out; nullopt when none is usable.
std::optional<ExrImage> mergedPasses(const scheduler::TileSpool& spool, const std::string& jobId,
                                     const std::vector<scheduler::Task>& passes) {
  std::vector<ExrImage> decoded;
  std::vector<uint32_t> samples;
  for (const scheduler::Task& pass : passes) {
    try {
      ExrImage image = decodeExr(spool.read(jobId, pass.id));
      if (!decoded.empty() && image.origin != decoded.front().origin) continue;
      decoded.push_back(std::move(image));
      samples.push_back(std::max(pass.sampleEnd - pass.sampleStart, 1u));
    } catch (const std::exception&) {
    }
  }
  if (decoded.size() <= 1)
    return decoded.empty() ? std::nullopt : std::optional<ExrImage>(std::move(decoded.front()));
  std::vector<scheduler::TilePass> weighted;
  for (size_t i = 0; i < decoded.size(); ++i) weighted.push_back({&decoded[i].image, samples[i]});
  try {
    ExrImage result;
    result.origin = decoded.front().origin;
    result.image = scheduler::mergeSamplePasses(weighted);
    return result;
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // passes of different sizes or channels: the assembly redoes them
  }
}

}  // namespace

std::string livePreviewPng(const scheduler::TileSpool& spool, const scheduler::JobRecord& job,
                           const std::vector<scheduler::Task>& doneTiles, int maxSide) {
  const int width = std::max(job.width, 1), height = std::max(job.height, 1);
  const double scale = std::min(1.0, static_cast<double>(maxSide) / std::max(width, height));
  Image8 out;
  out.width = std::max(1, static_cast<int>(std::lround(width * scale)));
  out.height = std::max(1, static_cast<int>(std::lround(height * scale)));
  out.channels = 3;
  out.pixels.assign(static_cast<size_t>(out.width) * out.height * 3, 0);
  const DisplayMapping mapping;
  for (const std::vector<scheduler::Task>& passes : scheduler::samplePassesByTile(doneTiles)) {
    const std::optional<ExrImage> merged = mergedPasses(spool, job.id, passes);
    if (!merged) continue;  // nothing usable spooled: shown black
    const ImageBuffer& image = merged->image;
    int rgb[3] = {channelIndex(image.channels, "R"), channelIndex(image.channels, "G"),
                  channelIndex(image.channels, "B")};
    if (rgb[0] < 0) continue;
    for (int& c : rgb)
      if (c < 0) c = rgb[0];  // a single-channel image shows grey
    const int x0 = merged->origin.x, y0 = merged->origin.y;
    for (int oy = std::max(0, firstOutput(y0, scale));
         oy < std::min(out.height, firstOutput(y0 + image.height, scale)); ++oy) {
      const int sy = std::clamp(static_cast<int>((oy + 0.5) / scale) - y0, 0, image.height - 1);
      for (int ox = std::max(0, firstOutput(x0, scale));
           ox < std::min(out.width, firstOutput(x0 + image.width, scale)); ++ox) {
        const int sx = std::clamp(static_cast<int>((ox + 0.5) / scale) - x0, 0, image.width - 1);
        uint8_t* pixel = &out.pixels[(static_cast<size_t>(oy) * out.width + ox) * 3];
        for (int c = 0; c < 3; ++c) {
          const float level = displayEncode(
              image.pixels[(static_cast<size_t>(sy) * image.width + sx) * image.channels.size() +
                           static_cast<size_t>(rgb[c])],
              mapping);
          pixel[c] = static_cast<uint8_t>(std::lround(level * 255.0f));
        }
      }
    }
  }
  return encodePng(out, mapping);
}

}  // namespace tessera::node
