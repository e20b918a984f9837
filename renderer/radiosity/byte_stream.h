#pragma once
// Little-endian bytes in and out for the radiosity wire formats (solutions, states, round
// deltas): a writer that appends plain values, and a reader that checks every read against the
// bytes left and throws RadiosityError naming the field and offset, so damaged input never
// crashes and never yields NaN.
#include <Imath/ImathColor.h>
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/rgb.h"

namespace tessera::radiosity {

static_assert(std::endian::native == std::endian::little,
              "radiosity bytes are little-endian and written by memcpy");

class ByteWriter {
 public:
  template <typename T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void colour(const Imath::C3f& c) {
    put(c.x);
    put(c.y);
    put(c.z);
  }
  void colours(const std::vector<Imath::C3f>& cs) {
    for (const auto& c : cs) colour(c);
  }
  void rgbds(const std::vector<RgbD>& cs) {
    for (const auto& c : cs) {
      put(c.x);
      put(c.y);
      put(c.z);
    }
  }
  std::vector<uint8_t> bytes;
};

class ByteReader {
 public:
  // `what` starts every error message, e.g. "radiosity solution bytes".
  ByteReader(const std::vector<uint8_t>& bytes, std::string what)
      : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
  T get(const char* field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return v;
  }
  void need(size_t size, const char* field) const {
    if (bytes_.size() - offset_ < size)
      throw RadiosityError(
          fmt::format("{}: truncated at offset {} reading '{}' (need {} bytes, {} left)", what_,
                      offset_, field, size, bytes_.size() - offset_));
  }
  // A count of items of `itemSize` bytes each that must fit in what is left.
  uint64_t count(const char* field, size_t itemSize) {
    const size_t at = offset_;
    const uint64_t n = get<uint64_t>(field);
    if (itemSize > 0 && n > (bytes_.size() - offset_) / itemSize)
      throw RadiosityError(
          fmt::format("{}: '{}' at offset {} says {} items, but only {} bytes follow", what_, field,
                      at, n, bytes_.size() - offset_));
    return n;
  }
  float finite(const char* field) {
    const size_t at = offset_;
    const float v = get<float>(field);
    if (!std::isfinite(v))
      throw RadiosityError(
          fmt::format("{}: '{}' at offset {} is {}, expected a finite value", what_, field, at, v));
    return v;
  }
  double finiteDouble(const char* field) {
    const size_t at = offset_;
    const double v = get<double>(field);
    if (!std::isfinite(v))
      throw RadiosityError(
          fmt::format("{}: '{}' at offset {} is {}, expected a finite value", what_, field, at, v));
    return v;
  }
  std::vector<RgbD> rgbds(size_t n, const char* field) {
    std::vector<RgbD> cs;
    cs.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      const double r = finiteDouble(field), g = finiteDouble(field), b = finiteDouble(field);
      cs.emplace_back(r, g, b);
    }
    return cs;
  }
  Imath::C3f colour(const char* field) {
    const float r = finite(field), g = finite(field), b = finite(field);
    return Imath::C3f(r, g, b);
  }
  std::vector<Imath::C3f> colours(size_t n, const char* field) {
    std::vector<Imath::C3f> cs;
    cs.reserve(n);
    for (size_t i = 0; i < n; ++i) cs.push_back(colour(field));
    return cs;
  }
  size_t offset() const { return offset_; }
  size_t size() const { return bytes_.size(); }

 private:
  const std::vector<uint8_t>& bytes_;
  std::string what_;
  size_t offset_ = 0;
};

// Reads the 8-byte magic and the version a radiosity wire format starts with; throws
// RadiosityError naming `what` when either is not the one this build writes.
inline void readMagicAndVersion(ByteReader& r, const std::vector<uint8_t>& bytes,
                                const char (&magic)[8], uint32_t version, const char* what) {
  r.need(sizeof(magic), "magic");
  if (std::memcmp(bytes.data(), magic, sizeof(magic)) != 0)
    throw RadiosityError(fmt::format("{}: offset 0 does not start with '{}'", what,
                                     std::string(magic, sizeof(magic))));
  for (size_t i = 0; i < sizeof(magic); ++i) r.get<char>("magic");
  const uint32_t found = r.get<uint32_t>("version");
  if (found != version)
    throw RadiosityError(fmt::format("{}: version {} at offset 8, this build reads version {}",
                                     what, found, version));
}

}  // namespace tessera::radiosity
