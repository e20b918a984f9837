#pragma once
// The one exception type for bad scenes: the message names the file, line or field path.
#include <stdexcept>
#include <string>

namespace tessera {

class SceneError : public std::runtime_error {
 public:
  explicit SceneError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace tessera
