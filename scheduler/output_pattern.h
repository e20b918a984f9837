#pragma once
// Output names of a job's frames: "shot.####.exr" -> "shot.0007.exr". Paths stay relative to the
// master's output root; validation refuses absolute paths and `..` before they get here.
#include <string>

namespace tessera::scheduler {

// The run of '#' becomes the zero-padded frame number (at least as wide as the run). A pattern
// without '#' is used as is for a single frame; for several frames ".####" goes before ".exr".
std::string framePath(const std::string& pattern, int frame, bool severalFrames);

// The preview PNG beside a frame: same name with ".png" instead of ".exr".
std::string previewPath(const std::string& framePath);

}  // namespace tessera::scheduler
