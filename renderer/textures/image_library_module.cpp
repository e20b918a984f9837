#include "renderer/textures/image_library_module.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleFile = "tessera_oiio.so";

struct LoadedModule {
  ImageLibrary* library = nullptr;  // lives as long as the process: the module is never closed
  std::string error;
};

std::vector<fs::path> moduleDirectories() {
  if (const char* dir = std::getenv("TESSERA_MODULE_DIR"); dir && *dir) return {fs::path(dir)};
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    dirs.push_back(bin);
    dirs.push_back((bin / ".." / "lib" / "tessera").lexically_normal());
#if defined(TESSERA_BUILD_DIR) && defined(TESSERA_BUILD_MODULE_DIR)
    // Benchmarks and fuzzers sit deeper in the build tree than ../lib/tessera reaches.
    const fs::path build = fs::path(TESSERA_BUILD_DIR).lexically_normal();
    if (std::mismatch(build.begin(), build.end(), exe.begin(), exe.end()).first == build.end())
      dirs.push_back(fs::path(TESSERA_BUILD_MODULE_DIR));
#endif
  }
  return dirs;
}

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& part : parts) out += (out.empty() ? "" : separator) + part;
  return out;
}

LoadedModule loadModule() {
  const std::vector<fs::path> dirs = moduleDirectories();
  std::vector<std::string> looked, failures;
  for (const fs::path& dir : dirs) {
    looked.push_back(dir.string());
    const std::string file = (dir / kModuleFile).string();
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      failures.push_back(why ? why : file + ": unknown error");
      continue;
    }
    auto factory = reinterpret_cast<ImageLibraryFactory>(dlsym(handle, kImageLibraryFactorySymbol));
    if (!factory) {
      const char* why = dlerror();
      return {nullptr, fmt::format("image module '{}' has no {}: {}", file,
                                   kImageLibraryFactorySymbol, why ? why : "no such symbol")};
    }
    ImageLibrary* library = factory(kImageLibraryInterfaceVersion);
    if (!library)
      return {nullptr, fmt::format("image module '{}' is from another build of Tessera "
                                   "(interface version {} expected) or could not start",
                                   file, kImageLibraryInterfaceVersion)};
    return {library, {}};
  }
  return {nullptr,
          fmt::format("reading image files needs the module '{}', which could not be "
                      "loaded; looked in: {}; dlerror: {}",
                      kModuleFile, looked.empty() ? "(no directory)" : joined(looked, ", "),
                      failures.empty() ? "-" : joined(failures, "; "))};
}

}  // namespace

ImageLibrary& imageLibrary() {
  static std::once_flag once;
  static LoadedModule loaded;
  std::call_once(once, [] { loaded = loadModule(); });
  if (!loaded.library) throw TextureError(loaded.error);
  return *loaded.library;
}

}  // namespace tessera::textures
