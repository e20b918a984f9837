// What each "model only what the scene requires" decision saves: the same scene rendered with
// and without the feature that the plan leaves out when it is not needed.
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include "renderer/frame_renderer.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"

namespace {
using namespace tessera;

v1::Scene scene() {
  v1::Scene s =
      loadSceneFile(std::string(TESSERA_BENCH_SOURCE_DIR) + "/scenes/spheres-point-lights.txtpb");
  s.mutable_camera()->set_width(160);
  s.mutable_camera()->set_height(120);
  return s;
}

void render(benchmark::State& state, const v1::Scene& s) {
  PreparedFrame frame(s, std::string(TESSERA_BENCH_SOURCE_DIR) + "/scenes", 0);
  tbb::task_arena one(1);
  for (auto _ : state) one.execute([&] { benchmark::DoNotOptimize(renderFrame(frame, 32)); });
}

// Motion geometry: every object animated by a motion too small to see, against a static scene.
void BM_StaticScene(benchmark::State& state) {
  render(state, scene());
}
void BM_SameSceneWithMotionGeometry(benchmark::State& state) {
  v1::Scene s = scene();
  s.mutable_timeline()->set_shutter_close(0.02);
  for (auto& o : *s.mutable_objects()) {
    auto* a = o.mutable_animation();
    auto* k0 = a->add_keyframes();
    k0->set_time(0);
    *k0->mutable_transform() = o.transform();
    auto* k1 = a->add_keyframes();
    k1->set_time(1);
    *k1->mutable_transform() = o.transform();
    k1->mutable_transform()->mutable_translate()->set_x(o.transform().translate().x() + 1e-6);
  }
  render(state, s);
}
BENCHMARK(BM_StaticScene)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SameSceneWithMotionGeometry)->Unit(benchmark::kMillisecond);

// Lens samples: a pinhole against a lens too small to blur.
void BM_Pinhole(benchmark::State& state) {
  render(state, scene());
}
void BM_NegligibleLens(benchmark::State& state) {
  v1::Scene s = scene();
  s.mutable_camera()->mutable_lens()->set_aperture_radius(1e-7);
  s.mutable_camera()->mutable_lens()->set_focus_distance(6);
  render(state, s);
}
BENCHMARK(BM_Pinhole)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NegligibleLens)->Unit(benchmark::kMillisecond);

// One shadow ray for a point light against the same light as a tiny 16-zone area light.
void BM_PointLights(benchmark::State& state) {
  render(state, scene());
}
void BM_TinyAreaLights(benchmark::State& state) {
  v1::Scene s = scene();
  for (auto& l : *s.mutable_lights()) {
    v1::Vec3 p = l.point().position();
    v1::Rgb i = l.point().intensity();
    const double side = 1e-3;
    auto* r = l.mutable_rect();
    p.set_x(p.x() - side / 2);
    p.set_z(p.z() - side / 2);
    *r->mutable_corner() = p;
    r->mutable_edge1()->set_z(side);
    r->mutable_edge2()->set_x(side);
    // Radiance so that the intensity towards the floor matches: I = L * A.
    r->mutable_radiance()->set_r(i.r() / (side * side));
    r->mutable_radiance()->set_g(i.g() / (side * side));
    r->mutable_radiance()->set_b(i.b() / (side * side));
  }
  render(state, s);
}
BENCHMARK(BM_PointLights)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TinyAreaLights)->Unit(benchmark::kMillisecond);

// Output channels: RGBA only against every layer, written as EXR.
void writeWith(benchmark::State& state, bool allLayers) {
  v1::Scene s = scene();
  if (allLayers)
    for (const char* c : {"depth", "normal", "albedo", "samples", "variance"})
      s.mutable_render()->mutable_output()->add_channels(c);
  PreparedFrame frame(s, std::string(TESSERA_BENCH_SOURCE_DIR) + "/scenes", 0);
  ImageBuffer img = renderFrame(frame, 32);
  std::string path = "/tmp/tessera_bench_channels.exr";
  for (auto _ : state) writeExrFile(path, img);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
void BM_ExrRgbaOnly(benchmark::State& state) {
  writeWith(state, false);
}
void BM_ExrAllLayers(benchmark::State& state) {
  writeWith(state, true);
}
BENCHMARK(BM_ExrRgbaOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExrAllLayers)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
