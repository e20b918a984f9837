// Costs of the surface-detail building blocks, for choosing filter quality and sampling
// strategies: image lookups by filter (anisotropic vs trilinear vs none), procedural solids,
// anisotropic lobe sampling and environment importance sampling.
#include <OpenImageIO/imageio.h>
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "renderer/textures/anisotropic_gloss_lobe.h"
#include "renderer/textures/image_textures.h"
#include "renderer/textures/lat_long_environment.h"
#include "renderer/textures/marble_texture.h"
#include "renderer/textures/perlin_noise.h"
#include "renderer/textures/wood_texture.h"

namespace tessera::textures {
namespace {

// A fixed low-discrepancy-ish stream so every run does identical work.
float fraction(uint32_t i, float multiplier) {
  const float x = static_cast<float>(i) * multiplier;
  return x - std::floor(x);
}

struct TextureFixture {
  std::filesystem::path dir;
  ImageTextures textures;
  TextureId id;
  TextureFixture()
      : dir(std::filesystem::temp_directory_path() /
            ("tessera-bench-textures-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(dir);
    const int size = 1024;
    std::vector<float> pixels(static_cast<size_t>(size) * size * 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        for (int c = 0; c < 3; ++c)
          pixels[(static_cast<size_t>(y) * size + x) * 3 + c] =
              ((x / 16 + y / 16 + c) % 2) ? 0.9f : 0.1f;
    const std::string file = (dir / "tex_bench.exr").string();
    auto out = OIIO::ImageOutput::create(file);
    out->open(file, OIIO::ImageSpec(size, size, 3, OIIO::TypeDesc::FLOAT));
    out->write_image(OIIO::TypeDesc::FLOAT, pixels.data());
    out->close();
    id = textures.load(file, "bench", "map_Kd");
  }
  ~TextureFixture() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

TextureFixture& fixture() {
  static TextureFixture f;
  return f;
}

// Footprints 8 texels wide, 4:1 anisotropic (a plane seen at about 75 degrees).
void BM_ImageLookup(benchmark::State& state) {
  const auto filter = static_cast<TextureFilter>(state.range(0));
  TextureFixture& f = fixture();
  const TextureFootprint footprint{8.0f / 1024, 0.0f, 0.0f, 2.0f / 1024};
  uint32_t i = 0;
  for (auto _ : state) {
    const Imath::V2f st(fraction(i, 0.7548776662f), fraction(i, 0.5698402910f));
    benchmark::DoNotOptimize(f.textures.lookupColor(f.id, st, footprint, filter));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ImageLookup)
    ->Arg(static_cast<int>(TextureFilter::kAnisotropic))
    ->Arg(static_cast<int>(TextureFilter::kTrilinear))
    ->Arg(static_cast<int>(TextureFilter::kNearestLevel));

// Scene-preparation cost of one texture: read, sRGB-decode, mip-map into the cache, open.
void BM_LoadTexture(benchmark::State& state) {
  TextureFixture& f = fixture();
  const int size = static_cast<int>(state.range(0));
  const std::string file = (f.dir / ("tex_load_" + std::to_string(size) + ".png")).string();
  {
    std::vector<uint8_t> pixels(static_cast<size_t>(size) * size * 3);
    for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>((i * 37) & 255);
    auto out = OIIO::ImageOutput::create(file);
    out->open(file, OIIO::ImageSpec(size, size, 3, OIIO::TypeDesc::UINT8));
    out->write_image(OIIO::TypeDesc::UINT8, pixels.data());
    out->close();
  }
  for (auto _ : state) {
    ImageTextures textures;  // fresh each time: load() would otherwise return the cached id
    benchmark::DoNotOptimize(textures.load(file, "bench", "map_Kd"));
  }
  state.SetItemsProcessed(state.iterations() * size * size);
}
BENCHMARK(BM_LoadTexture)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

void BM_PerlinNoise(benchmark::State& state) {
  const PerlinNoise noise(1);
  uint32_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(noise.noise(
        {fraction(i, 0.754f) * 10, fraction(i, 0.569f) * 10, fraction(i, 0.411f) * 10}));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PerlinNoise);

void BM_Marble(benchmark::State& state) {
  const MarbleTexture marble(MarbleParameters{});
  uint32_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        marble.evaluate({fraction(i, 0.754f), fraction(i, 0.569f), fraction(i, 0.411f)}));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Marble);

void BM_Wood(benchmark::State& state) {
  const WoodTexture wood(WoodParameters{});
  uint32_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        wood.evaluate({fraction(i, 0.754f), fraction(i, 0.569f), fraction(i, 0.411f)}));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Wood);

void BM_AnisotropicLobeSample(benchmark::State& state) {
  const AnisotropicGlossLobe lobe({100.0f, 10.0f, Imath::C3f(0.9f)}, TangentFrame{});
  const Imath::V3f wo = Imath::V3f(0.3f, 0.2f, 0.9f).normalized();
  uint32_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lobe.sample(wo, fraction(i, 0.7548776662f), fraction(i, 0.5698f)));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AnisotropicLobeSample);

LatLongEnvironment& environment() {
  static LatLongEnvironment env = [] {
    const int w = 1024, h = 512;
    std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          rgb[(static_cast<size_t>(y) * w + x) * 3 + c] =
              (std::abs(x - 300) < 4 && std::abs(y - 150) < 4) ? 500.0f : 0.2f + 0.1f * c;
    return LatLongEnvironment(std::move(rgb), w, h);
  }();
  return env;
}

void BM_EnvironmentSample(benchmark::State& state) {
  const LatLongEnvironment& env = environment();
  uint32_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env.sample(fraction(i, 0.7548776662f), fraction(i, 0.5698402910f)));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EnvironmentSample);

void BM_EnvironmentLookup(benchmark::State& state) {
  const LatLongEnvironment& env = environment();
  uint32_t i = 0;
  for (auto _ : state) {
    const Imath::V3f d =
        LatLongEnvironment::uvToDirection({fraction(i, 0.7548776662f), fraction(i, 0.5698402910f)});
    benchmark::DoNotOptimize(env.radiance(d));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EnvironmentLookup);

}  // namespace
}  // namespace tessera::textures

BENCHMARK_MAIN();
