#pragma once
// Shared by the image_io tests: deterministic test images and a scratch directory per test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "renderer/util/image_buffer.h"

namespace tessera::testing {

// Values spread over several decades, both signs, so rounding paths are all exercised.
inline ImageBuffer randomImage(int width, int height, std::vector<std::string> channels,
                               float scale = 100.0f, uint32_t seed = 7) {
  ImageBuffer image(width, height, std::move(channels));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> decade(-6, 0);
  for (float& v : image.pixels) v = unit(rng) * scale * std::pow(10.0f, float(decade(rng)));
  return image;
}

// Runs `exrheader` (from the openexr package) when it is installed; empty otherwise.
inline std::string exrheaderOutput(const std::filesystem::path& file) {
  if (std::system("command -v exrheader > /dev/null 2>&1") != 0) return "";
  std::string output;
  FILE* pipe = ::popen(("exrheader '" + file.string() + "' 2>&1").c_str(), "r");
  if (!pipe) return "";
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  ::pclose(pipe);
  return output;
}

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("tessera_image_io_") + info->test_suite_name() + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::filesystem::path dir_;
};

}  // namespace tessera::testing
