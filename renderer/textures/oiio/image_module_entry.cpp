// The tessera_oiio module's one exported symbol (see image_library.h). The module is built with
// hidden visibility, so nothing else of it can bind to the program's own symbols.
#include "renderer/textures/image_library.h"
#include "renderer/textures/oiio/oiio_image_library.h"

extern "C" __attribute__((visibility("default"))) tessera::textures::ImageLibrary*
tessera_create_image_library(int interfaceVersion) {
  if (interfaceVersion != tessera::textures::kImageLibraryInterfaceVersion) return nullptr;
  try {
    static tessera::textures::OiioImageLibrary library;
    return &library;
  } catch (...) {
    return nullptr;
  }
}
