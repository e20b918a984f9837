#pragma once
// The one exception type of the textures library: a texture that cannot be used. The message
// always names the file (or parameter) and, where known, the material that asked for it, so a
// user can fix the scene without reading code.
#include <stdexcept>
#include <string>

namespace tessera {

class TextureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tessera
