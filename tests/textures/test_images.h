#pragma once
// Images the texture tests generate on the fly (written with OpenImageIO into a TempDirectory).
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/temp_directory.h"

namespace tessera::textures::testing {

// Writes a constant w x h image of `channels` channels with the given pixel type.
inline void writeConstant(const std::filesystem::path& file, int w, int h, int channels,
                          float value, OIIO::TypeDesc format) {
  auto out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, channels, format);
  ASSERT_TRUE(out->open(file.string(), spec)) << out->geterror();
  std::vector<float> pixels(static_cast<size_t>(w) * h * channels, value);
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

// A mip-mapped texture whose MIP level L is filled with the value L (maketx's custom MIP
// images): a lookup then reads back which levels the filter used.
inline std::filesystem::path writeLevelCodedMipmap(const TempDirectory& dir, int size) {
  std::vector<std::string> levelFiles;
  for (int level = 0; size >> level >= 1; ++level) {
    const std::filesystem::path file = dir / ("tex_level" + std::to_string(level) + ".exr");
    writeConstant(file, size >> level, size >> level, 1, static_cast<float>(level),
                  OIIO::TypeDesc::FLOAT);
    levelFiles.push_back(file.string());
  }
  std::string mipImages;
  for (size_t i = 1; i < levelFiles.size(); ++i) mipImages += (i > 1 ? ";" : "") + levelFiles[i];
  OIIO::ImageSpec config;
  config.tile_width = config.tile_height = 16;
  config.format = OIIO::TypeDesc::FLOAT;
  config.attribute("maketx:mipimages", mipImages);
  const std::filesystem::path texture = dir / "tex_levels_mip.exr";
  EXPECT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, levelFiles[0],
                                               texture.string(), config))
      << OIIO::geterror();
  return texture;
}

}  // namespace tessera::textures::testing
