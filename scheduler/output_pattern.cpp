#include "scheduler/output_pattern.h"

#include <fmt/format.h>

namespace tessera::scheduler {

std::string framePath(const std::string& pattern, int frame, bool severalFrames) {
  std::string withHashes = pattern;
  size_t first = withHashes.find('#');
  if (first == std::string::npos) {
    if (!severalFrames) return pattern;
    const size_t dot = withHashes.rfind('.');
    withHashes.insert(dot == std::string::npos ? withHashes.size() : dot, ".####");
    first = withHashes.find('#');
  }
  size_t last = first;
  while (last < withHashes.size() && withHashes[last] == '#') ++last;
  const int width = static_cast<int>(last - first);
  const std::string number =
      frame < 0 ? fmt::format("-{:0{}}", -frame, width) : fmt::format("{:0{}}", frame, width);
  return withHashes.substr(0, first) + number + withHashes.substr(last);
}

std::string previewPath(const std::string& framePath) {
  const size_t dot = framePath.rfind('.');
  const size_t slash = framePath.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return framePath + ".png";
  return framePath.substr(0, dot) + ".png";
}

}  // namespace tessera::scheduler
