// `--threads N` is N render threads in all on the local farm, however many workers share them.
#include "node/cli/thread_share.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace tessera::node {
namespace {

int total(const std::vector<int>& share) {
  return std::accumulate(share.begin(), share.end(), 0);
}

TEST(ThreadShare, TheWorkersThreadsAddUpToTheTotal) {
  for (int threads = 1; threads <= 17; ++threads)
    for (int workers = 1; workers <= threads; ++workers) {
      const auto share = shareThreads(threads, workers, 2);
      ASSERT_EQ(share.size(), static_cast<size_t>(workers));
      EXPECT_EQ(total(share), threads) << threads << " threads, " << workers << " workers";
      const auto [low, high] = std::minmax_element(share.begin(), share.end());
      EXPECT_GE(*low, 1);
      EXPECT_LE(*high - *low, 1) << "an even split";
      EXPECT_TRUE(std::is_sorted(share.rbegin(), share.rend())) << "the first ones take more";
    }
}

TEST(ThreadShare, DefaultsAreOneWorkerWithEveryCore) {
  EXPECT_EQ(shareThreads(0, 0, 8), std::vector<int>{8});
  EXPECT_EQ(shareThreads(2, 0, 8), std::vector<int>{2});
  EXPECT_EQ(shareThreads(0, 0, 0), std::vector<int>{1}) << "unknown core count";
  EXPECT_EQ(shareThreads(0, 3, 2), (std::vector<int>{1, 1, 1})) << "one per worker at least";
  EXPECT_EQ(shareThreads(0, 2, 5), (std::vector<int>{3, 2}));
  EXPECT_EQ(shareThreads(5, 3, 64), (std::vector<int>{2, 2, 1}));
}

TEST(ThreadShare, MoreWorkersThanThreadsIsRefusedNamingTheFlags) {
  try {
    shareThreads(2, 3, 8);
    FAIL() << "3 workers on 2 threads were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--workers 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--threads 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(shareThreads(-1, 1, 8), std::invalid_argument);
  EXPECT_THROW(shareThreads(1, -1, 8), std::invalid_argument);
}

}  // namespace
}  // namespace tessera::node
