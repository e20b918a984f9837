// Farm efficiency: the local farm (in-process master, N worker threads over loopback gRPC)
// against the in-process render of the same frame, at 64 x 64 tiles and 16 spp; and the
// per-tile overhead (EXR encode + decode) against the tile's render time.
// Efficiency = time(in-process) / time(local farm); goal above 0.95.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "node/cli/local_farm.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"

namespace {

using namespace tessera;

// Benchmarks get no source-dir define; this file sits in tests/bench/ of the source tree.
const std::string kScene =
    (std::filesystem::path(__FILE__).parent_path() / "../../scenes/motion-blur.txtpb")
        .lexically_normal()
        .string();

v1::Scene benchScene() {
  v1::Scene scene = loadSceneFile(kScene);
  scene.mutable_render()->set_samples_per_pixel(16);
  scene.mutable_render()->set_tile_size(64);
  // 384 x 256: 24 tiles, so two workers are not left waiting on one slow last tile.
  scene.mutable_camera()->set_width(384);
  scene.mutable_camera()->set_height(256);
  return scene;
}

std::filesystem::path scratch() {
  auto directory =
      std::filesystem::temp_directory_path() / ("tessera-bench-farm-" + std::to_string(getpid()));
  std::filesystem::create_directories(directory);
  return directory;
}

// The whole frame as one rect on every core, written as EXR: what `render --in-process` does.
void BM_InProcessFrame(benchmark::State& state) {
  const v1::Scene scene = benchScene();
  const auto out = scratch() / "in-process.exr";
  for (auto _ : state) {
    const auto frame = prepareFrame(scene, std::filesystem::path(kScene).parent_path(), 0);
    const ImageBuffer image =
        renderRect(*frame, PixelRect{0, 0, static_cast<int>(scene.camera().width()),
                                     static_cast<int>(scene.camera().height())});
    writeExrFile(out, image);
  }
}
BENCHMARK(BM_InProcessFrame)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// state.range(0) workers of one thread each.
void BM_LocalFarmFrame(benchmark::State& state) {
  node::LocalFarmOptions options;
  options.scenePath = kScene;
  options.scene = benchScene();
  options.output = (scratch() / "farm.exr").string();
  options.frameStart = 0;
  options.frameEnd = 0;
  options.workers = static_cast<int>(state.range(0));
  options.threads = options.workers;  // one thread per worker
  options.writePreview = false;
  options.quiet = true;
  for (auto _ : state)
    if (node::runLocalFarm(options) != 0) state.SkipWithError("local farm failed");
}
BENCHMARK(BM_LocalFarmFrame)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// One 64 x 64 tile on one thread, and the encode + decode the farm adds to it.
void BM_TileRender(benchmark::State& state) {
  const v1::Scene scene = benchScene();
  const auto frame = prepareFrame(scene, std::filesystem::path(kScene).parent_path(), 0);
  for (auto _ : state) benchmark::DoNotOptimize(renderRect(*frame, PixelRect{128, 64, 192, 128}));
}
BENCHMARK(BM_TileRender)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

void BM_TileEncodeDecode(benchmark::State& state) {
  const v1::Scene scene = benchScene();
  const auto frame = prepareFrame(scene, std::filesystem::path(kScene).parent_path(), 0);
  const ImageBuffer tile = renderRect(*frame, PixelRect{128, 64, 192, 128});
  size_t bytes = 0;
  for (auto _ : state) {
    const EncodedExr encoded = encodeExr(tile, {128, 64});
    bytes = encoded.bytes.size();
    benchmark::DoNotOptimize(decodeExr(encoded.bytes));
  }
  state.counters["exr_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_TileEncodeDecode)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
