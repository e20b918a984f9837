#pragma once
// Tiles for intake and assembly tests: pixel values are a pure function of (frame, x, y,
// channel) and exact in half precision, so decoded frames can be compared with ==.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "renderer/image_io/exr_memory.h"
#include "scheduler/task.h"

namespace tessera::scheduler::testing {

inline float expectedValue(int frame, int x, int y, size_t channel) {
  return static_cast<float>((frame * 7 + x * 3 + y * 5 + static_cast<int>(channel)) % 256) / 256.0f;
}

inline ImageBuffer tileImage(const Task& task,
                             std::vector<std::string> channels = {"R", "G", "B", "A"}) {
  ImageBuffer image(task.width(), task.height(), std::move(channels));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (size_t c = 0; c < image.channelCount(); ++c)
        image.at(x, y, c) = expectedValue(task.frame, task.x0 + x, task.y0 + y, c);
  return image;
}

inline std::string tileBytes(const Task& task) {
  return encodeExr(tileImage(task), {task.x0, task.y0}).bytes;
}

inline std::filesystem::path scratchDirectory(const std::string& name) {
  auto directory = std::filesystem::temp_directory_path() /
                   ("tessera-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  return directory;
}

}  // namespace tessera::scheduler::testing
