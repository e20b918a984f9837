#include "renderer/tile_renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "renderer/camera_ray_batch.h"
#include "renderer/integrator.h"
#include "renderer/prepared_frame.h"
#include "renderer/radiosity_bridge.h"

namespace tessera {

std::shared_ptr<const PreparedFrame> prepareFrame(const v1::Scene& scene,
                                                  const std::filesystem::path& assetRoot, int frame,
                                                  const RadiositySnapshots* snapshots) {
  std::shared_ptr<const FrameBuild> build = buildFrame(scene, assetRoot, frame);
  RenderPlan plan = planFrame(scene, frame, summarizeGeometry(scene, build->geometry));
  std::shared_ptr<const RadiositySolutionView> radiosity;
  if (plan.radiosity) radiosity = solveFrameRadiosity(build, plan, snapshots);
  return std::make_shared<const PreparedFrame>(std::move(build), std::move(plan),
                                               std::move(radiosity));
}

namespace {

void addStats(RenderStats& into, const RenderStats& from) {
  auto add = [](std::atomic<uint64_t>& a, const std::atomic<uint64_t>& b) {
    a.fetch_add(b.load(std::memory_order_relaxed), std::memory_order_relaxed);
  };
  add(into.cameraRays, from.cameraRays);
  add(into.shadowRays, from.shadowRays);
  add(into.bounceRays, from.bounceRays);
  add(into.samples, from.samples);
  add(into.nonFiniteSamples, from.nonFiniteSamples);
}

struct PixelResult {
  double sum[3] = {0, 0, 0};
  double sumSq[3] = {0, 0, 0};
  uint32_t count = 0;
  uint32_t hits = 0;
  float minDepth = 0;
  Vec3 normalSum{0, 0, 0};
  Color albedoSum{0, 0, 0};
};

// Renders one pixel: jittered sets of samples until the sample count (and, with adaptive
// subdivision, the pixel's noise) is satisfied.
PixelResult renderPixel(const PreparedFrame& frame, int x, int y, CameraRayBatch& batch,
                        RenderStats* stats, const std::optional<SampleRange>& range) {
  const EffectiveSettings& s = frame.settings();
  // A set is grid x grid; fewer samples than a full grid shrink the grid so every cell is used.
  uint32_t grid = std::min<uint32_t>(
      s.pixelGrid, static_cast<uint32_t>(std::sqrt(static_cast<double>(s.samplesPerPixel))));
  grid = std::max<uint32_t>(grid, 1);
  PixelSampler sampler(s.seed, frame.frame(), x, y, grid);
  const uint32_t setSize = sampler.samplesPerSet();
  const uint32_t baseSamples = s.samplesPerPixel;
  const uint32_t maxSamples =
      range ? range->end : (s.adaptiveThreshold > 0 ? s.adaptiveMaxSamples : baseSamples);
  PixelResult r;
  r.minDepth = std::numeric_limits<float>::max();
  uint32_t index = range ? range->begin : 0;
  uint32_t target = range ? range->end : baseSamples;
  // Counted here and added to `stats` once per pixel: an atomic add per sample costs more than
  // the rest of the bookkeeping.
  uint64_t traced = 0, nonFinite = 0;
  // The camera rays of up to kMaxSamples samples at a time are traced together; a run never
  // passes `target`, where adaptive subdivision decides whether to go on.
  while (index < target) {
    batch.trace(x, y, sampler, index, std::min(target - index, CameraRayBatch::kMaxSamples));
    for (uint32_t i = 0; i < batch.size(); ++i) {
      PrimaryInfo primary;
      Color L = estimateRadiance(frame, batch.ray(i), batch.hit(i), batch.sampler(i), stats,
                                 &primary, batch.differential(i));
      if (!isFinite(L)) {
        // Counted, reported and dropped: a NaN never reaches the image.
        ++nonFinite;
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        r.sum[c] += L[c];
        r.sumSq[c] += static_cast<double>(L[c]) * L[c];
      }
      ++r.count;
      if (primary.hit) {
        ++r.hits;
        r.minDepth = std::min(r.minDepth, primary.depth);
        r.normalSum += primary.normal;
        r.albedoSum += primary.albedo;
      }
    }
    // The next batch's samplers start from the seeds these samples hashed.
    for (uint32_t i = 0; i < batch.size(); ++i) sampler.adoptSeeds(batch.sampler(i));
    index += batch.size();
    traced += batch.size();
    // Only where the samples reached `target`: a run is at most a packet, so it can end before.
    if (index == target && target < maxSamples && r.count > 1) {
      // Adaptive subdivision: the standard error of the luminance relative to its mean.
      double n = r.count;
      double mean = 0, var = 0;
      const double w[3] = {0.2126, 0.7152, 0.0722};
      for (int c = 0; c < 3; ++c) {
        double m = r.sum[c] / n;
        mean += w[c] * m;
        var += w[c] * std::max(0.0, r.sumSq[c] / n - m * m);
      }
      double relErr = std::sqrt(var / n) / std::max(mean, 1e-3);
      if (relErr > s.adaptiveThreshold) target = std::min(maxSamples, target + setSize);
    }
  }
  if (stats) {
    stats->cameraRays.fetch_add(traced, std::memory_order_relaxed);
    stats->samples.fetch_add(traced, std::memory_order_relaxed);
    stats->nonFiniteSamples.fetch_add(nonFinite, std::memory_order_relaxed);
  }
  return r;
}

}  // namespace

ImageBuffer renderRect(const PreparedFrame& frame, PixelRect rect, RenderStats* stats,
                       const std::atomic<bool>* cancel, std::optional<SampleRange> samples,
                       TileStatistics* statistics) {
  const auto names = outputChannels(frame.scene());
  ImageBuffer image(rect.width(), rect.height(), names);
  const int iZ = image.channelIndex("Z"), iN = image.channelIndex("N.X"),
            iAlb = image.channelIndex("albedo.R"), iS = image.channelIndex("samples.Y"),
            iVar = image.channelIndex("variance.R");
  // Per pixel, combined in row-major order afterwards so that the statistics, like the pixels,
  // do not depend on how the blocks were split among threads.
  std::vector<PixelSums> sums(statistics ? static_cast<size_t>(rect.width()) * rect.height() : 0);
  // Pixels are independent pure functions of their coordinates, so the split into blocks and
  // threads cannot change a single bit of the result.
  tbb::parallel_for(tbb::blocked_range2d<int>(rect.y0, rect.y1, 8, rect.x0, rect.x1, 8),
                    [&](const tbb::blocked_range2d<int>& block) {
                      if (cancel && cancel->load(std::memory_order_relaxed)) return;
                      // Counted per block and added once: shared counters bumped per ray
                      // bounce their cache line between the cores.
                      RenderStats local;
                      RenderStats* counters = stats ? &local : nullptr;
                      CameraRayBatch batch(frame);
                      for (int y = block.rows().begin(); y < block.rows().end(); ++y) {
                        for (int x = block.cols().begin(); x < block.cols().end(); ++x) {
                          PixelResult r = renderPixel(frame, x, y, batch, counters, samples);
                          int lx = x - rect.x0, ly = y - rect.y0;
                          if (statistics) {
                            PixelSums& p = sums[static_cast<size_t>(ly) * rect.width() + lx];
                            std::copy(r.sum, r.sum + 3, p.sum);
                            std::copy(r.sumSq, r.sumSq + 3, p.sumSquares);
                            p.count = r.count;
                          }
                          double n = std::max<uint32_t>(r.count, 1);
                          for (int c = 0; c < 3; ++c)
                            image.at(lx, ly, c) = static_cast<float>(r.sum[c] / n);
                          image.at(lx, ly, 3) = static_cast<float>(r.hits / n);
                          if (iZ >= 0) image.at(lx, ly, iZ) = r.hits ? r.minDepth : 0.0f;
                          if (iN >= 0) {
                            Vec3 nn = normalizedSafe(r.normalSum, Vec3(0, 0, 0));
                            for (int c = 0; c < 3; ++c) image.at(lx, ly, iN + c) = nn[c];
                          }
                          if (iAlb >= 0)
                            for (int c = 0; c < 3; ++c)
                              image.at(lx, ly, iAlb + c) = r.hits ? r.albedoSum[c] / r.hits : 0.0f;
                          if (iS >= 0) image.at(lx, ly, iS) = static_cast<float>(r.count);
                          if (iVar >= 0)
                            for (int c = 0; c < 3; ++c) {
                              double m = r.sum[c] / n;
                              double var = std::max(0.0, r.sumSq[c] / n - m * m);
                              image.at(lx, ly, iVar + c) = static_cast<float>(var / n);
                            }
                        }
                      }
                      if (stats) addStats(*stats, local);
                    });
  if (statistics) *statistics = tileStatistics(sums, rect.width(), rect.height());
  return image;
}

}  // namespace tessera
