#pragma once
// The one exception image_io throws: its message names the file (or "EXR bytes") and the problem,
// so callers can show it to a user as is.
#include <stdexcept>
#include <string>

namespace tessera {

class ImageIoError : public std::runtime_error {
 public:
  explicit ImageIoError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace tessera
