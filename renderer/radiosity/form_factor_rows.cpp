#include "renderer/radiosity/form_factor_rows.h"

namespace tessera::radiosity {

FormFactorRows::FormFactorRows(const FormFactorCalculator& calculator, size_t patchCount,
                               size_t cacheBytes)
    : calculator_(calculator),
      patchCount_(patchCount),
      maxCachedRows_(patchCount == 0 ? 0 : cacheBytes / (patchCount * sizeof(float))),
      cached_(patchCount) {}

std::shared_ptr<const FormFactorRow> FormFactorRows::row(int shooter) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (cached_[shooter]) return cached_[shooter];
  }
  auto fresh = std::make_shared<FormFactorRow>();
  calculator_.computeRow(shooter, *fresh);
  computed_.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(mutex_);
  if (cached_[shooter]) return cached_[shooter];
  if (cachedCount_ < maxCachedRows_) {
    cached_[shooter] = fresh;
    ++cachedCount_;
  }
  return fresh;
}

}  // namespace tessera::radiosity
