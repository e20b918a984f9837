#include "renderer/image_io/exr_content_digest.h"

#include <fmt/format.h>

#include <charconv>
#include <cstring>

namespace tessera {
namespace {

// FNV-1a over 32-bit words: simple, fast enough for tiles, and fixed by this file alone.
class Fnv1a {
 public:
  void add(uint32_t word) {
    for (int i = 0; i < 4; ++i) {
      hash_ ^= (word >> (8 * i)) & 0xffu;
      hash_ *= 0x100000001b3ull;
    }
  }
  void add(const std::string& text) {
    add(static_cast<uint32_t>(text.size()));
    for (unsigned char c : text) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ull;
    }
  }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

void addBox(Fnv1a& fnv, const Imath::Box2i& box) {
  for (int v : {box.min.x, box.min.y, box.max.x, box.max.y}) fnv.add(static_cast<uint32_t>(v));
}

}  // namespace

uint64_t exrContentDigest(const ExrImage& exr) {
  Fnv1a fnv;
  addBox(fnv, exr.dataWindow());
  addBox(fnv, exr.displayWindow);
  fnv.add(exr.storedType == ExrPixelType::Half ? 1u : 2u);
  fnv.add(static_cast<uint32_t>(exr.image.channels.size()));
  for (const std::string& name : exr.image.channels) fnv.add(name);
  for (float v : exr.image.pixels) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    fnv.add(bits);
  }
  return fnv.value();
}

std::string digestToHex(uint64_t digest) {
  return fmt::format("{:016x}", digest);
}

std::optional<uint64_t> digestFromHex(const std::string& text) {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value, 16);
  if (ec != std::errc() || ptr != end || text.size() != 16) return std::nullopt;
  return value;
}

}  // namespace tessera
