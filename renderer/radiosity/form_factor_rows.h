#pragma once
// Form-factor rows on demand, kept while they fit in a memory budget. Progressive refinement
// needs one row per shot and may shoot a patch many times; small scenes keep every row (a full
// matrix), big ones recompute, as Cohen et al. intended. Caching never changes a result: rows
// are deterministic and rounded to float before they are stored or used.
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "renderer/radiosity/form_factor_calculator.h"

namespace tessera::radiosity {

class FormFactorRows {
 public:
  // Rows of `shooterCount` shooters (PatchMesh::shooters) to `patchCount` patches.
  FormFactorRows(const FormFactorCalculator& calculator, size_t shooterCount, size_t patchCount,
                 size_t cacheBytes);

  // Thread-safe.
  std::shared_ptr<const FormFactorRow> row(int shooter) const;
  bool isCached(int shooter) const;
  // Computes, in parallel, the rows of `shooters` that are not cached yet, while the cache has
  // room for them (beyond it they would be thrown away, so nothing is computed).
  void prefetch(const std::vector<int>& shooters) const;

  uint64_t rowsComputed() const { return computed_.load(std::memory_order_relaxed); }
  size_t patchCount() const { return patchCount_; }

 private:
  const FormFactorCalculator& calculator_;
  size_t patchCount_;
  size_t maxCachedRows_;
  mutable std::mutex mutex_;
  mutable std::vector<std::shared_ptr<const FormFactorRow>> cached_;
  mutable size_t cachedCount_ = 0;
  mutable std::atomic<uint64_t> computed_{0};
};

}  // namespace tessera::radiosity
