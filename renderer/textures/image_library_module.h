#pragma once
// The image library, loaded from its module (tessera_oiio.so) on first use, once per process,
// whichever thread asks first. Looked for in $TESSERA_MODULE_DIR alone when that is set;
// otherwise next to the running executable, in <executable's dir>/../lib/tessera (the install
// layout: <prefix>/bin/tessera, <prefix>/lib/tessera/tessera_oiio.so) and, for executables of
// the build tree, in the build tree's lib/tessera.
#include "renderer/textures/image_library.h"

namespace tessera::textures {

// Throws TextureError naming the module file, the directories looked in and dlerror() when it
// cannot be loaded (the same error on every call).
ImageLibrary& imageLibrary();

}  // namespace tessera::textures
