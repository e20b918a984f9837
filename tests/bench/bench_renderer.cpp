// Renderer throughput: the full pipeline's primary rays against bare Embree loops over the same
// rays and scene (rtcIntersect1 per ray, and rtcIntersect16 per pixel's 16 rays), and the Cornell
// box at 512 x 512, 16 spp, on 1 and 2 threads.
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "renderer/embree_scene.h"
#include "renderer/frame_renderer.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "renderer/util/embree_ray.h"

namespace {
using namespace tessera;

v1::Scene cornell(int res, uint32_t spp, uint32_t depth) {
  v1::Scene s = loadSceneFile(std::string(TESSERA_BENCH_SOURCE_DIR) +
                              "/scenes/cornell-box/cornell_box.txtpb");
  s.mutable_camera()->set_width(res);
  s.mutable_camera()->set_height(res);
  s.mutable_render()->set_samples_per_pixel(spp);
  s.mutable_render()->set_max_depth(depth);
  return s;
}

const std::string& assets() {
  static std::string a = std::string(TESSERA_BENCH_SOURCE_DIR) + "/scenes/cornell-box";
  return a;
}

// The full pipeline's camera rays, near enough: a pixel's 16 on a 4 x 4 grid, pixel by pixel.
std::vector<Ray> jitteredCameraRays(const PreparedFrame& frame) {
  std::vector<Ray> rays;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int k = 0; k < 16; ++k)
        rays.push_back(frame.camera().generateRay(x + (k % 4 + 0.5f) / 4, y + (k / 4 + 0.5f) / 4,
                                                  Vec2(0.5f, 0.5f), 0));
  return rays;
}

void BM_PrimaryRaysFullPipeline(benchmark::State& state) {
  // max_depth 0: camera ray, hit, emission; no shading rays.
  v1::Scene s = cornell(256, 16, 0);
  PreparedFrame frame(s, assets(), 0);
  tbb::task_arena one(1);
  for (auto _ : state) {
    one.execute([&] { benchmark::DoNotOptimize(renderFrame(frame, 64)); });
  }
  state.counters["rays/s"] =
      benchmark::Counter(256.0 * 256 * 16 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PrimaryRaysFullPipeline)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PrimaryRaysBareEmbree(benchmark::State& state) {
  v1::Scene s = cornell(256, 16, 0);
  PreparedFrame frame(s, assets(), 0);
  // The same jittered camera rays, generated up front so only rtcIntersect1 is timed.
  const std::vector<Ray> rays = jitteredCameraRays(frame);
  RTCScene scene = frame.embree().handle();
  for (auto _ : state) {
    unsigned hits = 0;
    for (const Ray& r : rays) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      RTCRayHit rh =
          makeEmbreeRayHit(r.origin, r.direction, std::numeric_limits<float>::infinity(), 0);
      rtcIntersect1(scene, &ctx, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    benchmark::DoNotOptimize(hits);
  }
  state.counters["rays/s"] =
      benchmark::Counter(double(rays.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PrimaryRaysBareEmbree)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PrimaryRaysBareEmbreePackets(benchmark::State& state) {
  v1::Scene s = cornell(256, 16, 0);
  PreparedFrame frame(s, assets(), 0);
  // The same rays as BM_PrimaryRaysBareEmbree, a pixel's 16 in one rtcIntersect16 packet with
  // the coherent flag (as the pipeline traces them); the packet is filled inside the loop, as
  // the single-ray loop fills its RTCRayHit.
  const std::vector<Ray> rays = jitteredCameraRays(frame);
  RTCScene scene = frame.embree().handle();
  alignas(64) int valid[16];
  std::fill(valid, valid + 16, -1);
  for (auto _ : state) {
    unsigned hits = 0;
    for (size_t first = 0; first < rays.size(); first += 16) {
      RTCRayHit16 packet;
      for (int i = 0; i < 16; ++i) {
        const Ray& r = rays[first + i];
        setEmbreePacketLane(packet, i, r.origin, r.direction,
                            std::numeric_limits<float>::infinity(), 0);
      }
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(valid, scene, &ctx, &packet);
      for (int i = 0; i < 16; ++i) hits += packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    }
    benchmark::DoNotOptimize(hits);
  }
  state.counters["rays/s"] =
      benchmark::Counter(double(rays.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PrimaryRaysBareEmbreePackets)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CornellBox512x512x16spp(benchmark::State& state) {
  v1::Scene s = cornell(512, 16, 64);
  PreparedFrame frame(s, assets(), 0);
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    arena.execute([&] { benchmark::DoNotOptimize(renderFrame(frame, 64)); });
  }
}
BENCHMARK(BM_CornellBox512x512x16spp)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
