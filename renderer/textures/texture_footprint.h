#pragma once
// The footprint of one pixel sample in texture space: the partial derivatives of the texture
// coordinates (s, t) along the image's x and y directions, as ray differentials give them.
// OpenImageIO filters (EWA / anisotropic mip-mapping) over the ellipse these span.
namespace tessera::textures {

struct TextureFootprint {
  float dsdx = 0.0f, dtdx = 0.0f;  // change of (s, t) for one step in image x
  float dsdy = 0.0f, dtdy = 0.0f;  // change of (s, t) for one step in image y

  TextureFootprint scaled(float factor) const {
    return {dsdx * factor, dtdx * factor, dsdy * factor, dtdy * factor};
  }
};

}  // namespace tessera::textures
