#include "renderer/textures/lat_long_environment.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "renderer/textures/linear_image_reader.h"
#include "renderer/textures/texture_error.h"

namespace tessera::textures {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float luminance(float r, float g, float b) {
  return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

void validate(const std::vector<float>& rgb, int width, int height) {
  if (width < 1 || height < 2)
    throw TextureError(
        fmt::format("environment map: size {} x {} is too small, expected at least 1 x 2 texels",
                    width, height));
  if (rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
    throw TextureError(fmt::format("environment map: {} values given for {} x {} RGB texels",
                                   rgb.size(), width, height));
  // A NaN or infinite texel would poison the sampling distribution; negative radiance has no
  // meaning. Name the first bad texel so the map can be fixed.
  for (size_t i = 0; i < rgb.size(); ++i)
    if (!std::isfinite(rgb[i]) || rgb[i] < 0.0f) {
      const size_t texel = i / 3;
      throw TextureError(fmt::format(
          "environment map: texel (x {}, y {}) channel {} is {}, expected a finite value >= 0",
          texel % static_cast<size_t>(width), texel / static_cast<size_t>(width), i % 3, rgb[i]));
    }
}

// luminance x sin(theta) per texel, with the luminance maximised over the 3 x 3 neighbourhood
// (wrapping in u, clamping in v) so every direction bilinear lookup can light has density.
std::vector<float> samplingWeights(const std::vector<float>& rgb, int width, int height) {
  validate(rgb, width, height);
  std::vector<float> lum(static_cast<size_t>(width) * height);
  for (size_t i = 0; i < lum.size(); ++i)
    lum[i] = std::max(0.0f, luminance(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]));
  std::vector<float> weights(lum.size());
  for (int y = 0; y < height; ++y) {
    const float sinTheta =
        std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height));
    for (int x = 0; x < width; ++x) {
      float peak = 0.0f;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = std::clamp(y + dy, 0, height - 1);
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = ((x + dx) % width + width) % width;
          peak = std::max(peak, lum[static_cast<size_t>(yy) * width + xx]);
        }
      }
      weights[static_cast<size_t>(y) * width + x] = peak * sinTheta;
    }
  }
  return weights;
}

}  // namespace

LatLongEnvironment LatLongEnvironment::load(const std::filesystem::path& file,
                                            const std::string& owner,
                                            const LatLongEnvironmentOptions& options) {
  const DecodedImage image = readLinearImage(file, owner, TextureEncoding::kColor).image;
  if (image.height < 2)
    throw TextureError(fmt::format("{}: environment map '{}' is {} x {}, expected at least 2 rows",
                                   owner, file.string(), image.width, image.height));
  const size_t channels = static_cast<size_t>(image.channels);
  const size_t texels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  std::vector<float> rgb(texels * 3);
  for (size_t i = 0; i < texels; ++i) {
    // Grey (+ alpha) replicates to RGB; RGBA drops alpha.
    const bool grey = channels < 3;
    for (size_t c = 0; c < 3; ++c) rgb[3 * i + c] = image.pixels[i * channels + (grey ? 0 : c)];
  }
  try {
    return LatLongEnvironment(std::move(rgb), image.width, image.height, options);
  } catch (const TextureError& e) {
    throw TextureError(fmt::format("{}: '{}': {}", owner, file.string(), e.what()));
  }
}

LatLongEnvironment::LatLongEnvironment(std::vector<float> rgb, int width, int height,
                                       const LatLongEnvironmentOptions& options)
    : rgb_(std::move(rgb)),
      width_(width),
      height_(height),
      scale_(options.intensityScale),
      cosRotation_(std::cos(options.rotationDegrees * kPi / 180.0f)),
      sinRotation_(std::sin(options.rotationDegrees * kPi / 180.0f)),
      distribution_(samplingWeights(rgb_, width, height), static_cast<size_t>(width),
                    static_cast<size_t>(height)) {}

Imath::V2f LatLongEnvironment::directionToUv(const Imath::V3f& d) {
  const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
  const float phi = std::atan2(d.x, -d.z);
  float u = 0.5f + phi / (2.0f * kPi);
  if (u >= 1.0f) u -= 1.0f;
  return {std::clamp(u, 0.0f, 1.0f), theta / kPi};
}

Imath::V3f LatLongEnvironment::uvToDirection(const Imath::V2f& uv) {
  const float theta = uv.y * kPi;
  const float phi = (uv.x - 0.5f) * 2.0f * kPi;
  const float sinTheta = std::sin(theta);
  return {sinTheta * std::sin(phi), std::cos(theta), -sinTheta * std::cos(phi)};
}

Imath::V3f LatLongEnvironment::fromMap(const Imath::V3f& d) const {
  // Right-handed rotation about +y.
  return {cosRotation_ * d.x + sinRotation_ * d.z, d.y, -sinRotation_ * d.x + cosRotation_ * d.z};
}

Imath::V3f LatLongEnvironment::toMap(const Imath::V3f& d) const {
  return {cosRotation_ * d.x - sinRotation_ * d.z, d.y, sinRotation_ * d.x + cosRotation_ * d.z};
}

Imath::C3f LatLongEnvironment::texel(int x, int y) const {
  x = ((x % width_) + width_) % width_;
  y = std::clamp(y, 0, height_ - 1);
  const size_t i = (static_cast<size_t>(y) * width_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

Imath::C3f LatLongEnvironment::lookupUv(const Imath::V2f& uv) const {
  // Texel centres sit at (x + 0.5) / width.
  const float fx = uv.x * static_cast<float>(width_) - 0.5f;
  const float fy = uv.y * static_cast<float>(height_) - 0.5f;
  const float x0 = std::floor(fx), y0 = std::floor(fy);
  const float tx = fx - x0, ty = fy - y0;
  const int ix = static_cast<int>(x0), iy = static_cast<int>(y0);
  const Imath::C3f top = texel(ix, iy) * (1.0f - tx) + texel(ix + 1, iy) * tx;
  const Imath::C3f bottom = texel(ix, iy + 1) * (1.0f - tx) + texel(ix + 1, iy + 1) * tx;
  return (top * (1.0f - ty) + bottom * ty) * scale_;
}

Imath::C3f LatLongEnvironment::radiance(const Imath::V3f& direction) const {
  if (!std::isfinite(direction.x) || !std::isfinite(direction.y) || !std::isfinite(direction.z))
    return Imath::C3f(0.0f);
  return lookupUv(directionToUv(toMap(direction)));
}

EnvironmentSample LatLongEnvironment::sample(float u1, float u2) const {
  float uvDensity = 0.0f;
  const Imath::V2f uv = distribution_.sample({u1, u2}, &uvDensity);
  EnvironmentSample result;
  result.direction = fromMap(uvToDirection(uv));
  const float sinTheta = std::sin(uv.y * kPi);
  if (uvDensity <= 0.0f || sinTheta <= 0.0f) return result;  // pdf 0: the sample is discarded
  result.pdf = uvDensity / (2.0f * kPi * kPi * sinTheta);
  result.radiance = lookupUv(uv);
  return result;
}

float LatLongEnvironment::pdf(const Imath::V3f& direction) const {
  if (!std::isfinite(direction.x) || !std::isfinite(direction.y) || !std::isfinite(direction.z))
    return 0.0f;
  const Imath::V2f uv = directionToUv(toMap(direction));
  const float sinTheta = std::sin(uv.y * kPi);
  if (sinTheta <= 0.0f) return 0.0f;
  return distribution_.pdf(uv) / (2.0f * kPi * kPi * sinTheta);
}

}  // namespace tessera::textures
