#pragma once
// How an image texture lookup filters over the footprint ellipse.
namespace tessera::textures {

enum class TextureFilter {
  kAnisotropic,   // elliptical footprint, mip level from its minor axis (sharp and alias-free)
  kTrilinear,     // isotropic: mip level from the major axis (blurrier where seen at an angle)
  kNearestLevel,  // no mip-mapping: bilinear on the full-resolution level (aliases; tests)
};

}  // namespace tessera::textures
