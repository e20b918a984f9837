#include "node/cli/thread_share.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace tessera::node {

std::vector<int> shareThreads(int threads, int workers, int cores) {
  if (threads < 0)
    throw std::invalid_argument(fmt::format("--threads: expected >= 1 (got {})", threads));
  if (workers < 0)
    throw std::invalid_argument(fmt::format("--workers: expected >= 1 (got {})", workers));
  const int count = std::max(workers, 1);
  if (threads > 0 && count > threads)
    throw std::invalid_argument(
        fmt::format("--workers {}: more workers than --threads {} (each worker needs a thread of "
                    "its own; --threads is the total)",
                    count, threads));
  const int total = threads > 0 ? threads : std::max({1, count, cores});
  std::vector<int> share(count, total / count);
  for (int i = 0; i < total % count; ++i) ++share[i];
  return share;
}

}  // namespace tessera::node
