#pragma once
// The reference the farm must reproduce: the same scene rendered in this process as one
// rectangle covering the frame, stored with the same pixel type as the farm's frames.
#include "renderer/image_io/exr_memory.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"

namespace tessera::node::testing {

// A sample scene made small and cheap for tests; still a motion-blurred ball when `motion`.
inline v1::Scene tinyMotionScene(int width = 48, int height = 32, uint32_t spp = 4) {
  v1::Scene scene = loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/motion-blur.txtpb");
  scene.mutable_camera()->set_width(width);
  scene.mutable_camera()->set_height(height);
  scene.mutable_render()->set_samples_per_pixel(spp);
  scene.mutable_render()->set_tile_size(16);
  return scene;
}

// Pixels (half-rounded like the farm's EXR) of `frame` rendered in process.
inline std::vector<float> inProcessPixels(const v1::Scene& scene, int frame) {
  const auto prepared = prepareFrame(scene, std::string(TESSERA_SOURCE_DIR) + "/scenes", frame);
  const ImageBuffer image =
      renderRect(*prepared, PixelRect{0, 0, static_cast<int>(scene.camera().width()),
                                      static_cast<int>(scene.camera().height())});
  return decodeExr(encodeExr(image, {0, 0}).bytes, {1LL << 30, 256}).image.pixels;
}

}  // namespace tessera::node::testing
