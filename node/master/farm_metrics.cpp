#include "node/master/farm_metrics.h"

namespace tessera::node {

void FarmMetrics::frameAssembled(double seconds) {
  std::lock_guard lock(histogramMutex_);
  for (size_t i = 0; i < kAssemblyBuckets.size(); ++i)
    if (seconds <= kAssemblyBuckets[i]) ++assembly_.cumulative[i];
  ++assembly_.count;
  assembly_.sum += seconds;
}

FarmMetrics::Snapshot FarmMetrics::snapshot() const {
  Snapshot result;
  result.tileBytesUploaded = tileBytes_;
  result.assetBytesUploaded = assetBytes_;
  result.outputBytesFetched = fetchedBytes_;
  std::lock_guard lock(histogramMutex_);
  result.assemblySeconds = assembly_;
  return result;
}

}  // namespace tessera::node
