// image_io costs that the farm pays per tile and per frame: EXR tile encode/decode (the
// worker->master hop), frame assembly through TiledFrameWriter against one writeExrFile of the
// whole frame, and PNG preview quantisation. Run by hand; results in docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/quantize.h"
#include "renderer/image_io/tiled_frame_writer.h"

namespace tessera {
namespace {

// A smooth image with noise on top, like a rendered frame (pure noise would not compress).
ImageBuffer renderLike(int width, int height) {
  ImageBuffer image(width, height, {"R", "G", "B", "A"});
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float base = 0.5f + 0.4f * std::sin(x * 0.01f) * std::cos(y * 0.013f);
      image.at(x, y, 0) = base + noise(rng);
      image.at(x, y, 1) = 0.8f * base + noise(rng);
      image.at(x, y, 2) = 0.6f * base + noise(rng);
      image.at(x, y, 3) = 1.0f;
    }
  return image;
}

const ExrCompression kCompressions[] = {ExrCompression::Zip, ExrCompression::Piz,
                                        ExrCompression::None};

void BM_EncodeTile64(benchmark::State& state) {
  const ImageBuffer tile = renderLike(64, 64);
  const ExrCompression compression = kCompressions[state.range(0)];
  size_t bytes = 0;
  for (auto _ : state) {
    EncodedExr encoded = encodeExr(tile, {128, 64}, {.compression = compression});
    bytes = encoded.bytes.size();
    benchmark::DoNotOptimize(encoded.bytes.data());
  }
  state.SetLabel(toString(compression));
  state.counters["bytes"] = static_cast<double>(bytes);
  state.SetItemsProcessed(state.iterations() * 64 * 64);
}
BENCHMARK(BM_EncodeTile64)->DenseRange(0, 2);

void BM_DecodeTile64(benchmark::State& state) {
  const ExrCompression compression = kCompressions[state.range(0)];
  const std::string bytes =
      encodeExr(renderLike(64, 64), {128, 64}, {.compression = compression}).bytes;
  for (auto _ : state) {
    ExrImage decoded = decodeExr(bytes);
    benchmark::DoNotOptimize(decoded.image.pixels.data());
  }
  state.SetLabel(toString(compression));
  state.SetItemsProcessed(state.iterations() * 64 * 64);
}
BENCHMARK(BM_DecodeTile64)->DenseRange(0, 2);

std::filesystem::path scratchFile(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string("tessera_bench_") + std::to_string(::getpid()) + "_" + name);
}

struct Tile {
  ImageBuffer image;
  Imath::V2i origin;
};

std::vector<Tile> cut(const ImageBuffer& frame, int size) {
  std::vector<Tile> tiles;
  for (int y = 0; y < frame.height; y += size)
    for (int x = 0; x < frame.width; x += size) {
      const int w = std::min(size, frame.width - x), h = std::min(size, frame.height - y);
      Tile tile{ImageBuffer(w, h, frame.channels), {x, y}};
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
          for (size_t c = 0; c < frame.channelCount(); ++c)
            tile.image.at(i, j, c) = frame.at(x + i, y + j, c);
      tiles.push_back(std::move(tile));
    }
  return tiles;
}

// The baseline: the whole 1080p frame in memory, written once as a scanline EXR.
void BM_WriteFrameFile1080p(benchmark::State& state) {
  const ImageBuffer frame = renderLike(1920, 1080);
  const auto path = scratchFile("frame.exr");
  for (auto _ : state) writeExrFile(path, frame);
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * 1920 * 1080);
}
BENCHMARK(BM_WriteFrameFile1080p)->Unit(benchmark::kMillisecond);

// The master's way: 64x64 tiles in shuffled order into the partial file, then finish().
void BM_AssembleFrame1080p(benchmark::State& state) {
  const ImageBuffer frame = renderLike(1920, 1080);
  std::vector<Tile> tiles = cut(frame, 64);
  std::shuffle(tiles.begin(), tiles.end(), std::mt19937(2));
  const auto path = scratchFile("assembled.exr");
  for (auto _ : state) {
    TiledFrameWriter writer(path, {1920, 1080, 64, frame.channels, {}});
    for (const Tile& t : tiles) writer.writeTile(t.image, t.origin);
    writer.finish();
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * 1920 * 1080);
}
BENCHMARK(BM_AssembleFrame1080p)->Unit(benchmark::kMillisecond);

void BM_Quantize1080p(benchmark::State& state) {
  const ImageBuffer frame = renderLike(1920, 1080);
  const Dither dither = static_cast<Dither>(state.range(0));
  for (auto _ : state) {
    Image8 out = quantize(frame, {.dither = dither});
    benchmark::DoNotOptimize(out.pixels.data());
  }
  state.SetLabel(dither == Dither::None      ? "none"
                 : dither == Dither::Ordered ? "ordered"
                                             : "floyd-steinberg");
  state.SetItemsProcessed(state.iterations() * 1920 * 1080);
}
BENCHMARK(BM_Quantize1080p)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tessera

BENCHMARK_MAIN();
