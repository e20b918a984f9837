// Fuzz target: the OBJ/MTL loader. The input is an OBJ, optionally followed by a line
// "#--mtl--" and the MTL library (written as fuzz.mtl; the OBJ names it with "mtllib
// fuzz.mtl"). Bad input must end in SceneError.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/obj_import.h"
#include "renderer/scene_error.h"

namespace {

// Under the temporary directory: the loader's path rule refuses /dev (so not /dev/shm).
const std::filesystem::path& directory() {
  static const std::filesystem::path path = [] {
    auto dir =
        std::filesystem::temp_directory_path() / ("tessera-fuzz-obj-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
  }();
  return path;
}

void write(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string marker = "\n#--mtl--\n";
  const size_t split = input.find(marker);
  write(directory() / "fuzz.obj", input.substr(0, split));
  write(directory() / "fuzz.mtl",
        split == std::string::npos ? std::string() : input.substr(split + marker.size()));
  try {
    tessera::importObj(directory() / "fuzz.obj", directory());
  } catch (const tessera::SceneError&) {
  }
  return 0;
}
