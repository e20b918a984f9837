#pragma once
// How the local farm shares its render threads among its workers, so that `--threads N` means N
// render threads in all, as it does in-process.
#include <vector>

namespace tessera::node {

// Threads of each local worker. `threads` 0: one per core (`cores`), or one per worker when more
// workers are asked for. `workers` 0: one worker with every thread, so a frame is prepared once.
// The first workers take one more when the split is uneven; the sum is always the total.
// Throws std::invalid_argument naming --workers when it exceeds an explicit --threads.
std::vector<int> shareThreads(int threads, int workers, int cores);

}  // namespace tessera::node
