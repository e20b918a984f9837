#pragma once
// Counts the bytes held through operator new in this test binary (allocation_counter.cpp
// replaces the global operator new and delete), so a test can assert how much memory a piece of
// code held at its peak. malloc() from C libraries (libpng, zlib) is not seen.
#include <cstddef>

namespace tessera::testing {

// Bytes allocated through operator new and not yet freed.
size_t liveHeapBytes();
// The largest liveHeapBytes() since the last resetPeakHeapBytes().
size_t peakHeapBytes();
void resetPeakHeapBytes();

}  // namespace tessera::testing
