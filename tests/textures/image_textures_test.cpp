// Image textures through OpenImageIO: every supported format loads to the right linear
// values, errors name the file and the material, the mip level follows the footprint, and
// lookups are thread-safe and deterministic.
#include "renderer/textures/image_textures.h"

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "renderer/textures/texture_error.h"
#include "tests/support/temp_directory.h"
#include "tests/textures/test_images.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TempDirectory;
using testing::TestRandom;
using testing::writeConstant;
using testing::writeLevelCodedMipmap;

float srgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

TEST(ImageTextures, ReadsPngJpegExrAndHdrAsLinearValues) {
  TempDirectory dir;
  ImageTextures textures;
  const float encoded = 128.0f / 255.0f;
  struct Format {
    const char* name;
    OIIO::TypeDesc type;
    float stored;
    float expectedColor;  // after decoding to linear
    float tolerance;
  };
  const Format formats[] = {
      {"tex_grey.png", OIIO::TypeDesc::UINT8, encoded, srgbToLinear(encoded), 1e-3f},
      {"tex_grey.jpg", OIIO::TypeDesc::UINT8, encoded, srgbToLinear(encoded), 0.01f},
      {"tex_grey.exr", OIIO::TypeDesc::HALF, 0.3f, 0.3f, 1e-3f},
      {"tex_grey.hdr", OIIO::TypeDesc::FLOAT, 0.3f, 0.3f, 0.005f},
  };
  for (const Format& f : formats) {
    writeConstant(dir / f.name, 16, 8, 3, f.stored, f.type);
    const TextureId id = textures.load(dir / f.name, "grey", "map_Kd");
    EXPECT_EQ(textures.width(id), 16) << f.name;
    EXPECT_EQ(textures.height(id), 8) << f.name;
    const Imath::C3f c = textures.lookupColor(id, {0.3f, 0.6f}, {});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], f.expectedColor, f.tolerance) << f.name;
    EXPECT_NEAR(textures.meanColor(id).x, f.expectedColor, f.tolerance) << f.name;
  }
  // A data map (bump heights) keeps the stored value: no sRGB decoding.
  const TextureId height =
      textures.load(dir / "tex_grey.png", "grey", "bump", TextureEncoding::kData);
  EXPECT_NEAR(textures.lookupScalar(height, {0.5f, 0.5f}, {}), encoded, 1e-3f);
  // The same file with the same encoding is one texture.
  EXPECT_EQ(textures.load(dir / "tex_grey.png", "other", "map_Kd").index,
            textures.load(dir / "tex_grey.png", "grey", "map_Kd").index);
}

TEST(ImageTextures, SixteenBitAndAlphaAndGreyImages) {
  TempDirectory dir;
  ImageTextures textures;
  // 16-bit PNG: sRGB-decoded at full precision (kept as float, not half).
  const float encoded = 40000.0f / 65535.0f;
  writeConstant(dir / "tex_deep.png", 8, 8, 3, encoded, OIIO::TypeDesc::UINT16);
  const TextureId deep = textures.load(dir / "tex_deep.png", "deep", "map_Kd");
  EXPECT_NEAR(textures.lookupColor(deep, {0.5f, 0.5f}, {}).y, srgbToLinear(encoded), 1e-4f);
  // RGBA: the colour channels are decoded and looked up (alpha is not part of the colour).
  writeConstant(dir / "tex_rgba.png", 8, 8, 4, encoded, OIIO::TypeDesc::UINT16);
  const TextureId rgba = textures.load(dir / "tex_rgba.png", "leaf", "map_Kd");
  EXPECT_EQ(textures.channelCount(rgba), 4);
  EXPECT_NEAR(textures.lookupColor(rgba, {0.5f, 0.5f}, {}).z, srgbToLinear(encoded), 1e-4f);
  // One grey channel replicates into RGB.
  writeConstant(dir / "tex_grey1.exr", 8, 8, 1, 0.25f, OIIO::TypeDesc::FLOAT);
  const TextureId grey = textures.load(dir / "tex_grey1.exr", "grey", "map_Kd");
  EXPECT_EQ(textures.lookupColor(grey, {0.2f, 0.7f}, {}), Imath::C3f(0.25f));
  EXPECT_EQ(textures.meanColor(grey), Imath::C3f(0.25f));
}

void expectErrorNames(const std::function<void()>& action, const std::vector<std::string>& parts) {
  try {
    action();
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    const std::string message = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

TEST(ImageTextures, MissingOrUnreadableTexturesNameTheFileAndTheMaterial) {
  TempDirectory dir;
  ImageTextures textures;
  const std::filesystem::path missing = dir / "tex_nowhere.png";
  expectErrorNames([&] { textures.load(missing, "brass", "map_Kd"); },
                   {missing.string(), "material 'brass'", "map_Kd", "does not exist"});
  const std::filesystem::path broken = dir / "tex_broken.png";
  std::ofstream(broken) << "this is not a PNG file";
  expectErrorNames([&] { textures.load(broken, "rusty iron", "bump"); },
                   {broken.string(), "material 'rusty iron'", "bump"});
  expectErrorNames([&] { textures.load(dir.path(), "glass", "map_Ks"); },
                   {dir.path().string(), "material 'glass'", "directory"});
  expectErrorNames([&] { textures.meanColor(TextureId{}); }, {"never loaded"});
}

TEST(ImageTextures, MipLevelFollowsTheFootprint) {
  TempDirectory dir;
  const int size = 256;
  ImageTextures textures;
  const TextureId id =
      textures.load(writeLevelCodedMipmap(dir, size), "levels", "map_Kd", TextureEncoding::kData);
  float previous = -1.0f;
  for (float texels : {1.0f, 2.0f, 4.0f, 8.0f, 16.0f, 32.0f, 64.0f}) {
    const float w = texels / size;
    const TextureFootprint square{w, 0.0f, 0.0f, w};
    const float trilinear =
        textures.lookupScalar(id, {0.5f, 0.5f}, square, TextureFilter::kTrilinear);
    const float anisotropic =
        textures.lookupScalar(id, {0.5f, 0.5f}, square, TextureFilter::kAnisotropic);
    // A footprint `texels` wide reads level log2(texels) (within half a level).
    EXPECT_NEAR(trilinear, std::log2(texels), 0.5f) << texels;
    EXPECT_NEAR(anisotropic, std::log2(texels), 0.5f) << texels;
    EXPECT_GT(trilinear, previous);
    previous = trilinear;
    // Without mip-mapping the finest level is always read.
    EXPECT_EQ(textures.lookupScalar(id, {0.5f, 0.5f}, square, TextureFilter::kNearestLevel), 0.0f);
  }
  // An elongated footprint (32 x 2 texels): trilinear blurs to the long axis, the anisotropic
  // filter keeps the short axis's level and averages along the long one.
  const TextureFootprint stretched{32.0f / size, 0.0f, 0.0f, 2.0f / size};
  EXPECT_NEAR(textures.lookupScalar(id, {0.5f, 0.5f}, stretched, TextureFilter::kTrilinear), 5.0f,
              0.5f);
  EXPECT_LT(textures.lookupScalar(id, {0.5f, 0.5f}, stretched, TextureFilter::kAnisotropic), 2.5f);
}

TEST(ImageTextures, ConcurrentLookupsEqualSerialLookups) {
  TempDirectory dir;
  const int w = 64, h = 32;
  std::vector<float> pixels(static_cast<size_t>(w) * h * 3);
  TestRandom random(1);
  for (float& p : pixels) p = random.uniform();
  {
    auto out = OIIO::ImageOutput::create((dir / "tex_noise.exr").string());
    ASSERT_TRUE(out->open((dir / "tex_noise.exr").string(),
                          OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    out->close();
  }
  ImageTextures textures;
  const TextureId id = textures.load(dir / "tex_noise.exr", "noise", "map_Kd");
  const int count = 20000;
  std::vector<Imath::V2f> st(count);
  std::vector<TextureFootprint> fp(count);
  for (int i = 0; i < count; ++i) {
    st[i] = {random.uniform(-2, 2), random.uniform(-2, 2)};
    const float a = random.uniform(0, 0.05f), b = random.uniform(0, 0.05f);
    fp[i] = {a, random.uniform(-a, a), random.uniform(-b, b), b};
  }
  std::vector<Imath::C3f> serial(count), parallel(count);
  for (int i = 0; i < count; ++i) serial[i] = textures.lookupColor(id, st[i], fp[i]);
  tbb::parallel_for(0, count, [&](int i) { parallel[i] = textures.lookupColor(id, st[i], fp[i]); });
  for (int i = 0; i < count; ++i) ASSERT_EQ(serial[i], parallel[i]) << i;
  // Means of the filtered values stay within the texel range.
  for (const Imath::C3f& c : serial)
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(c[k] >= -1e-4f && c[k] <= 1.0001f);
}

}  // namespace
}  // namespace tessera::textures
