#include "renderer/frame_renderer.h"

#include <tbb/parallel_for.h>

#include <mutex>

#include "renderer/prepared_frame.h"

namespace tessera {

std::vector<PixelRect> tileGrid(int width, int height, int tileSize) {
  tileSize = std::max(1, tileSize);
  std::vector<PixelRect> tiles;
  for (int y = 0; y < height; y += tileSize)
    for (int x = 0; x < width; x += tileSize)
      tiles.push_back({x, y, std::min(width, x + tileSize), std::min(height, y + tileSize)});
  return tiles;
}

void blitTile(ImageBuffer& image, const ImageBuffer& tile, PixelRect rect) {
  const size_t nc = image.channelCount();
  for (int y = 0; y < rect.height(); ++y)
    for (int x = 0; x < rect.width(); ++x)
      for (size_t c = 0; c < nc; ++c) image.at(rect.x0 + x, rect.y0 + y, c) = tile.at(x, y, c);
}

ImageBuffer renderFrame(const PreparedFrame& frame, int tileSize, RenderStats* stats,
                        const std::function<void(int, int)>& progress) {
  const Camera& cam = frame.camera();
  ImageBuffer image(cam.width(), cam.height(), outputChannels(frame.scene()));
  auto tiles = tileGrid(cam.width(), cam.height(), tileSize);
  std::mutex mutex;
  int done = 0;
  tbb::parallel_for(size_t(0), tiles.size(), [&](size_t i) {
    ImageBuffer tile = renderRect(frame, tiles[i], stats);
    std::lock_guard lock(mutex);
    blitTile(image, tile, tiles[i]);
    ++done;
    if (progress) progress(done, static_cast<int>(tiles.size()));
  });
  return image;
}

}  // namespace tessera
