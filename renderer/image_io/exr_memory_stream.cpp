#include "renderer/image_io/exr_memory_stream.h"

#include <OpenEXR/Iex.h>

#include <cstring>

namespace tessera {

void MemoryOStream::write(const char c[], int n) {
  if (n <= 0) return;
  const uint64_t end = position_ + static_cast<uint64_t>(n);
  if (end > bytes_.size()) bytes_.resize(end);
  std::memcpy(bytes_.data() + position_, c, static_cast<size_t>(n));
  position_ = end;
}

bool MemoryIStream::read(char c[], int n) {
  if (n < 0 || position_ > bytes_.size() || static_cast<uint64_t>(n) > bytes_.size() - position_)
    throw Iex::InputExc("unexpected end of data (truncated EXR bytes)");
  std::memcpy(c, bytes_.data() + position_, static_cast<size_t>(n));
  position_ += static_cast<uint64_t>(n);
  return true;
}

}  // namespace tessera
