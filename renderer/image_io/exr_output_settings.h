#pragma once
// The EXR write options a scene asks for (render.output): pixel type, clamping to half, and the
// ZIP compression of frames. The one place they are derived, for the in-process render, the
// master's assembly and the worker's tiles (which then take the transport compression the
// master chose).
#include "renderer/image_io/exr_write_options.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

ExrWriteOptions exrWriteOptions(const v1::OutputSettings& output);

}  // namespace tessera
