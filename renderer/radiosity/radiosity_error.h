#pragma once
// The one exception the radiosity library throws: bad input or bad bytes, with a message that
// names the surface, triangle, field or byte offset at fault and what was expected.
#include <stdexcept>
#include <string>

namespace tessera::radiosity {

class RadiosityError : public std::runtime_error {
 public:
  explicit RadiosityError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace tessera::radiosity
