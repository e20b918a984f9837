#pragma once
// An equirectangular (latitude-longitude) environment map, HDR or EXR, y up.
//
// Convention between a direction d = (x, y, z) and image coordinates (u, v) in [0, 1]^2
// (u to the right, v down from the top row, as the file stores them):
//   theta = acos(y)                 polar angle from +y; v = theta / pi  (top row = straight up)
//   phi   = atan2(x, -z)            azimuth from -z towards +x; u = 0.5 + phi / (2 pi)
// so the image centre looks along -z (a default camera's view), u = 0.75 along +x and the
// left/right edges along +z. Inverse: d = (sin theta sin phi, cos theta, -sin theta cos phi).
// A rotation about +y by `rotationDegrees` (right-handed) turns the whole map.
//
// Lookup is bilinear over texel centres, wrapping in u and clamping in v. Importance sampling
// draws texels with probability proportional to luminance x sin(theta) (the solid angle a
// row's texels cover), using for each texel the largest luminance of its 3 x 3 neighbourhood
// so the density is positive wherever bilinear interpolation can be. The solid-angle pdf is
//   pdf(d) = pdf_uv(u, v) / (2 pi^2 sin theta).
#include <filesystem>
#include <string>
#include <vector>

#include "renderer/textures/environment.h"
#include "renderer/textures/piecewise_constant_distribution.h"

namespace tessera::textures {

struct LatLongEnvironmentOptions {
  float intensityScale = 1.0f;   // multiplies every texel
  float rotationDegrees = 0.0f;  // about +y
};

class LatLongEnvironment : public Environment {
 public:
  // From a file (any format the image module reads; HDR and EXR are linear already, 8-bit formats
  // are decoded from sRGB). Throws TextureError naming the file and `owner` (e.g.
  // "environment") when it is missing, unreadable, or has fewer than 2 rows.
  static LatLongEnvironment load(const std::filesystem::path& file, const std::string& owner,
                                 const LatLongEnvironmentOptions& options = {});
  // From linear RGB texels, row-major from the top row: rgb[(y * width + x) * 3 + c].
  LatLongEnvironment(std::vector<float> rgb, int width, int height,
                     const LatLongEnvironmentOptions& options = {});

  Imath::C3f radiance(const Imath::V3f& direction) const override;
  EnvironmentSample sample(float u1, float u2) const override;
  float pdf(const Imath::V3f& direction) const override;

  // The two halves of the convention above (before rotation).
  static Imath::V2f directionToUv(const Imath::V3f& direction);
  static Imath::V3f uvToDirection(const Imath::V2f& uv);

  int width() const { return width_; }
  int height() const { return height_; }
  // Texel lookup, bilinear, at image coordinates (u, v).
  Imath::C3f lookupUv(const Imath::V2f& uv) const;

 private:
  Imath::V3f toMap(const Imath::V3f& world) const;    // undo the rotation
  Imath::V3f fromMap(const Imath::V3f& local) const;  // apply the rotation
  Imath::C3f texel(int x, int y) const;

  std::vector<float> rgb_;
  int width_ = 0, height_ = 0;
  float scale_ = 1.0f;
  float cosRotation_ = 1.0f, sinRotation_ = 0.0f;
  PiecewiseConstant2D distribution_;
};

}  // namespace tessera::textures
