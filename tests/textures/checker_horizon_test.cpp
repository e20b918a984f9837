// A checkerboard plane receding to the horizon, rendered by a small pinhole camera with
// analytic per-sample footprints (the ray differentials of a plane hit) and Cook's 16 jittered
// samples per pixel. With footprint filtering the far region converges to the mean grey with
// low variance; point sampling the same texture aliases there. Near the camera the checks stay
// sharp, so the filter does not simply blur everything.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "renderer/textures/image_textures.h"
#include "renderer/textures/texture_mappings.h"
#include "tests/support/temp_directory.h"
#include "tests/textures/test_images.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TempDirectory;
using testing::TestRandom;

constexpr int kImageSize = 96;
constexpr int kGrid = 4;  // 4 x 4 jittered samples per pixel
constexpr float kDark = 0.05f, kLight = 0.95f;

// 8 x 8 squares of 8 texels each; the texture repeats every 8 world units (1 unit squares).
std::filesystem::path writeChecker(const TempDirectory& dir) {
  const int size = 64;
  std::vector<float> pixels(static_cast<size_t>(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      pixels[static_cast<size_t>(y) * size + x] = ((x / 8 + y / 8) % 2) ? kLight : kDark;
  const std::filesystem::path file = dir / "tex_checker.exr";
  auto out = OIIO::ImageOutput::create(file.string());
  EXPECT_TRUE(out->open(file.string(), OIIO::ImageSpec(size, size, 1, OIIO::TypeDesc::FLOAT)));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  out->close();
  return file;
}

struct Rendering {
  std::vector<float> pixels;          // kImageSize^2, -1 where the ray misses the plane
  std::vector<float> depthFootprint;  // world-space length of dP/dy per pixel
};

// Camera at height 1 looking along -z, 60 degree vertical field of view; the plane y = 0.
Rendering render(const ImageTextures& textures, TextureId id, TextureFilter filter,
                 bool useFootprint) {
  const float tanHalf = std::tan(std::numbers::pi_v<float> / 6.0f);
  const Imath::V3f origin(0, 1, 0), normal(0, 1, 0);
  const PlanarMapping plane(MappingFrame::fromAxis({0, 0, 0}, {0, 1, 0}, {1, 0, 0}));
  const LinearTextureMap map{8.0f, 0.0f, 8.0f, 0.0f};
  // Image-space derivatives of the (unnormalised) ray direction per pixel.
  const Imath::V3f dDdx(2.0f * tanHalf / kImageSize, 0, 0),
      dDdy(0, -2.0f * tanHalf / kImageSize, 0);
  Rendering result;
  result.pixels.assign(kImageSize * kImageSize, -1.0f);
  result.depthFootprint.assign(kImageSize * kImageSize, 0.0f);
  TestRandom random(99);
  for (int py = 0; py < kImageSize; ++py)
    for (int px = 0; px < kImageSize; ++px) {
      double sum = 0.0;
      int hits = 0;
      for (int cell = 0; cell < kGrid * kGrid; ++cell) {
        const float sx = px + (cell % kGrid + random.uniform()) / kGrid;
        const float sy = py + (cell / kGrid + random.uniform()) / kGrid;
        const Imath::V3f d((2.0f * sx / kImageSize - 1.0f) * tanHalf,
                           (1.0f - 2.0f * sy / kImageSize) * tanHalf, -1.0f);
        if (d.y >= -1e-6f) continue;
        const float t = -origin.dot(normal) / d.dot(normal);
        const Imath::V3f p = origin + d * t;
        // Differential of a plane hit: dP = t (dD - D (dD.n) / (D.n)); one sample of 16
        // covers a quarter pixel in each direction.
        const Imath::V3f dPdx = (dDdx - d * (dDdx.dot(normal) / d.dot(normal))) * (t / kGrid);
        const Imath::V3f dPdy = (dDdy - d * (dDdy.dot(normal) / d.dot(normal))) * (t / kGrid);
        const TextureCoordinates c = toTextureCoordinates(plane.parameterize(p), map, dPdx, dPdy);
        sum += textures.lookupScalar(id, c.st, useFootprint ? c.footprint : TextureFootprint{},
                                     filter);
        ++hits;
        if (cell == 0) result.depthFootprint[py * kImageSize + px] = dPdy.length() * kGrid;
      }
      if (hits == kGrid * kGrid)
        result.pixels[py * kImageSize + px] = static_cast<float>(sum / hits);
    }
  return result;
}

struct RegionStats {
  int count = 0;
  double mean = 0, deviation = 0;
  double sharpFraction = 0;  // pixels within 0.15 of the dark or light value
};

// Pixels whose footprint along depth lies in [minFootprint, maxFootprint) world units.
RegionStats statistics(const Rendering& r, float minFootprint, float maxFootprint) {
  RegionStats s;
  double sum = 0, sumSquares = 0;
  int sharp = 0;
  for (size_t i = 0; i < r.pixels.size(); ++i) {
    if (r.pixels[i] < 0 || r.depthFootprint[i] < minFootprint ||
        r.depthFootprint[i] >= maxFootprint)
      continue;
    sum += r.pixels[i];
    sumSquares += r.pixels[i] * r.pixels[i];
    if (std::fabs(r.pixels[i] - kDark) < 0.15f || std::fabs(r.pixels[i] - kLight) < 0.15f) ++sharp;
    ++s.count;
  }
  s.mean = sum / s.count;
  s.deviation = std::sqrt(std::max(0.0, sumSquares / s.count - s.mean * s.mean));
  s.sharpFraction = static_cast<double>(sharp) / s.count;
  return s;
}

TEST(CheckerHorizon, FarRegionConvergesToMeanGreyAt16Samples) {
  TempDirectory dir;
  ImageTextures textures;
  const TextureId id = textures.load(writeChecker(dir), "checker", "map_Kd");
  const float grey = 0.5f * (kDark + kLight);
  // "Far": one pixel spans more than 8 squares in depth, far beyond what 16 samples resolve.
  // Measured (seed 99): deviation 0.015 anisotropic, 0.007 trilinear, 0.099 point-sampled.
  const float farFootprint = 8.0f;
  for (TextureFilter filter : {TextureFilter::kAnisotropic, TextureFilter::kTrilinear}) {
    const RegionStats far = statistics(render(textures, id, filter, true), farFootprint, 1e30f);
    ASSERT_GT(far.count, 300);
    EXPECT_NEAR(far.mean, grey, 0.02);
    EXPECT_LT(far.deviation, 0.02);
  }
  // Point sampling the finest level: the same 16 samples alias into noise and moire.
  const RegionStats aliased =
      statistics(render(textures, id, TextureFilter::kNearestLevel, false), farFootprint, 1e30f);
  EXPECT_GT(aliased.deviation, 0.08);
  // Near the camera (a pixel spans under a tenth of a square) the anisotropic filter keeps the
  // checks crisp: most pixels are plainly dark or light.
  const RegionStats near =
      statistics(render(textures, id, TextureFilter::kAnisotropic, true), 0.0f, 0.1f);
  ASSERT_GT(near.count, 300);
  EXPECT_GT(near.sharpFraction, 0.75);
}

// Along the image's centre column, towards the horizon, the footprint grows and the mip level
// read grows with it as log2 of the footprint's width in texels (a texture whose level L holds
// the value L, at the checker's scale of 8 texels per unit).
TEST(CheckerHorizon, MipLevelFollowsTheFootprintTowardsTheHorizon) {
  TempDirectory dir;
  ImageTextures textures;
  const int size = 64;
  const TextureId levels = textures.load(testing::writeLevelCodedMipmap(dir, size), "levels",
                                         "map_Kd", TextureEncoding::kData);
  const float tanHalf = std::tan(std::numbers::pi_v<float> / 6.0f);
  const Imath::V3f origin(0, 1, 0), normal(0, 1, 0);
  const PlanarMapping plane(MappingFrame::fromAxis({0, 0, 0}, {0, 1, 0}, {1, 0, 0}));
  const LinearTextureMap map{8.0f, 0.0f, 8.0f, 0.0f};
  const Imath::V3f dDdx(2.0f * tanHalf / kImageSize, 0, 0),
      dDdy(0, -2.0f * tanHalf / kImageSize, 0);
  float previous = 0.0f, finest = 1e9f;
  int checkedRows = 0;
  for (int py = kImageSize - 1; py > kImageSize / 2; --py) {
    const Imath::V3f d(0.1f * tanHalf, (1.0f - 2.0f * (py + 0.5f) / kImageSize) * tanHalf, -1.0f);
    const float t = -origin.dot(normal) / d.dot(normal);
    const Imath::V3f p = origin + d * t;
    const Imath::V3f dPdx = (dDdx - d * (dDdx.dot(normal) / d.dot(normal))) * t;
    const Imath::V3f dPdy = (dDdy - d * (dDdy.dot(normal) / d.dot(normal))) * t;
    const TextureCoordinates c = toTextureCoordinates(plane.parameterize(p), map, dPdx, dPdy);
    const float major = std::max(std::hypot(c.footprint.dsdx, c.footprint.dtdx),
                                 std::hypot(c.footprint.dsdy, c.footprint.dtdy)) *
                        static_cast<float>(size);
    const float expected = std::clamp(std::log2(major), 0.0f, std::log2(float(size)));
    const float level = textures.lookupScalar(levels, c.st, c.footprint, TextureFilter::kTrilinear);
    EXPECT_NEAR(level, expected, 0.6f) << "row " << py << " footprint " << major << " texels";
    // Rows are visited from the bottom of the image up to the horizon: never a finer level.
    EXPECT_GE(level, previous - 1e-3f) << "row " << py;
    previous = level;
    finest = std::min(finest, level);
    ++checkedRows;
  }
  EXPECT_EQ(checkedRows, kImageSize / 2 - 1);
  // The column spans the whole pyramid: from the finest levels near the camera to the
  // coarsest at the horizon.
  EXPECT_LT(finest, 1.0f);
  EXPECT_GT(previous, 5.0f);
  EXPECT_LT(textures.lookupScalar(levels, {0.5f, 0.5f}, {}, TextureFilter::kTrilinear), 0.01f);
}

}  // namespace
}  // namespace tessera::textures
