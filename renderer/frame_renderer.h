#pragma once
// A whole frame rendered on this machine, tile by tile (tiles in parallel on oneTBB). The
// pixels are the same for any tile size or thread count: tiles only decide the work split.
#include <functional>

#include "renderer/tile_renderer.h"

namespace tessera {

// Splits a width x height image into tiles of `tileSize`, row-major from the top left.
std::vector<PixelRect> tileGrid(int width, int height, int tileSize);

// `progress(done, total)` is called after each tile (from worker threads, serialised).
ImageBuffer renderFrame(const PreparedFrame& frame, int tileSize, RenderStats* stats = nullptr,
                        const std::function<void(int, int)>& progress = {});

// Copies `tile` (rendered for `rect`) into `image` at the rectangle's place.
void blitTile(ImageBuffer& image, const ImageBuffer& tile, PixelRect rect);

}  // namespace tessera
