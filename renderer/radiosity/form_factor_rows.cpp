#include "renderer/radiosity/form_factor_rows.h"

#include <tbb/parallel_for.h>

namespace tessera::radiosity {

FormFactorRows::FormFactorRows(const FormFactorCalculator& calculator, size_t shooterCount,
                               size_t patchCount, size_t cacheBytes)
    : calculator_(calculator),
      patchCount_(patchCount),
      maxCachedRows_(patchCount == 0 ? 0 : cacheBytes / (patchCount * sizeof(float))),
      cached_(shooterCount) {}

std::shared_ptr<const FormFactorRow> FormFactorRows::row(int shooter) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (cached_[shooter]) return cached_[shooter];
  }
  auto fresh = std::make_shared<FormFactorRow>();
  calculator_.computeRow(shooter, *fresh);
  fresh->seen.clear();
  for (size_t j = 0; j < fresh->toPatch.size(); ++j)
    if (fresh->toPatch[j] != 0.0f) fresh->seen.push_back(static_cast<uint32_t>(j));
  computed_.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(mutex_);
  if (cached_[shooter]) return cached_[shooter];
  if (cachedCount_ < maxCachedRows_) {
    cached_[shooter] = fresh;
    ++cachedCount_;
  }
  return fresh;
}

bool FormFactorRows::isCached(int shooter) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cached_[shooter] != nullptr;
}

void FormFactorRows::prefetch(const std::vector<int>& shooters) const {
  std::vector<int> missing;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int s : shooters)
      if (!cached_[s] && cachedCount_ + missing.size() < maxCachedRows_) missing.push_back(s);
  }
  tbb::parallel_for(size_t{0}, missing.size(), [&](size_t k) { row(missing[k]); });
}

}  // namespace tessera::radiosity
