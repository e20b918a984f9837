#include "tests/image_io/allocation_counter.h"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

std::atomic<size_t> live{0};
std::atomic<size_t> peak{0};

void* allocate(size_t size) {
  void* p = std::malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  const size_t now = live.fetch_add(malloc_usable_size(p)) + malloc_usable_size(p);
  size_t seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
  return p;
}

void release(void* p) {
  if (!p) return;
  live.fetch_sub(malloc_usable_size(p));
  std::free(p);
}

}  // namespace

// The array, nothrow and sized forms of libstdc++ forward to these two.
void* operator new(size_t size) {
  return allocate(size);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete(void* p, size_t) noexcept {
  release(p);
}

namespace tessera::testing {

size_t liveHeapBytes() {
  return live.load();
}
size_t peakHeapBytes() {
  return peak.load();
}
void resetPeakHeapBytes() {
  peak.store(live.load());
}

}  // namespace tessera::testing
