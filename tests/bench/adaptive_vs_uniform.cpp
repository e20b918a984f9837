// Farm-level adaptive sampling against uniform sampling at the same total sample count.
// Runs the farm's own pieces in one process, tile by tile: renderRect of a sample pass with its
// tile statistics (what a worker uploads), nextSamplePass (the master's decision) and
// mergeSamplePasses (the master's merge); tests/farm/adaptive_sampling_test.cpp checks that the
// farm's frame is this per-tile result. Prints, for uniform spp N and for each target E, the
// mean samples per pixel spent and the relMSE against the reference (tessera compare's measure),
// and for each adaptive point the uniform relMSE at the same samples and the uniform samples
// that reach the same relMSE (log-log interpolation between the uniform points).
//
//   adaptive_vs_uniform SCENE --res WxH [--reference REF.exr | --reference-spp N]
//       [--base-spp 4] [--max-spp 256] [--tile 32] [--exclude-above X] [--targets E1,E2,...]
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_metrics.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"
#include "scheduler/sample_pass_decision.h"
#include "scheduler/sample_pass_merge.h"

namespace {

using namespace tessera;

struct Args {
  std::string scene, reference;
  int width = 160, height = 120, tile = 32;
  uint32_t referenceSpp = 0, baseSpp = 4, maxSpp = 256;
  double excludeAbove = 1e30;
  std::vector<double> targets{0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002};
};

std::vector<double> parseList(const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) values.push_back(std::stod(item));
  return values;
}

struct Pass {
  ImageBuffer image;
  TileStatistics statistics;
};

class TileRenders {
 public:
  TileRenders(const PreparedFrame& frame, int width, int height, int tile)
      : frame_(frame), width_(width), height_(height), tile_(tile) {}

  std::vector<PixelRect> tiles() const {
    std::vector<PixelRect> rects;
    for (int y = 0; y < height_; y += tile_)
      for (int x = 0; x < width_; x += tile_)
        rects.push_back({x, y, std::min(x + tile_, width_), std::min(y + tile_, height_)});
    return rects;
  }

  // Renders (once) samples [start, end) of a tile.
  const Pass& pass(const PixelRect& rect, uint32_t start, uint32_t end) {
    const auto key = std::make_tuple(rect.x0, rect.y0, start, end);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    Pass pass;
    pass.image =
        renderRect(frame_, rect, nullptr, nullptr, SampleRange{start, end}, &pass.statistics);
    return cache_.emplace(key, std::move(pass)).first->second;
  }

 private:
  const PreparedFrame& frame_;
  int width_, height_, tile_;
  std::map<std::tuple<int, int, uint32_t, uint32_t>, Pass> cache_;
};

void paste(ImageBuffer& frame, const ImageBuffer& tile, const PixelRect& rect) {
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x)
      for (size_t c = 0; c < tile.channelCount(); ++c)
        frame.at(rect.x0 + x, rect.y0 + y, c) = tile.at(x, y, c);
}

struct Point {
  double meanSpp = 0, relMse = 0;
  int tilesWithPasses = 0;
};

// log-log interpolation of y(x) through the points (x increasing).
double interpolate(const std::vector<std::pair<double, double>>& points, double x) {
  if (x <= points.front().first) return points.front().second;
  for (size_t i = 1; i < points.size(); ++i)
    if (x <= points[i].first) {
      const double t =
          std::log(x / points[i - 1].first) / std::log(points[i].first / points[i - 1].first);
      return std::exp(std::log(points[i - 1].second) +
                      t * (std::log(points[i].second) - std::log(points[i - 1].second)));
    }
  return std::nan("");
}

int run(const Args& args) {
  v1::Scene scene = loadSceneFile(args.scene);
  scene.mutable_camera()->set_width(args.width);
  scene.mutable_camera()->set_height(args.height);
  scene.mutable_render()->set_samples_per_pixel(args.baseSpp);
  scene.mutable_render()->set_adaptive_threshold(0);
  const auto root = std::filesystem::absolute(args.scene).parent_path();
  const auto frame = prepareFrame(scene, root, scene.timeline().frame_start());
  ImageBuffer reference;
  if (!args.reference.empty()) {
    reference = readExrFile(args.reference).image;
  } else {
    // Its own seed: a reference sharing the ladder's first samples would flatter it.
    v1::Scene own = scene;
    own.mutable_render()->set_seed(scene.render().seed() + 7919);
    const auto ownFrame = prepareFrame(own, root, own.timeline().frame_start());
    reference = renderRect(*ownFrame, {0, 0, args.width, args.height}, nullptr, nullptr,
                           SampleRange{0, args.referenceSpp});
  }
  TileRenders renders(*frame, args.width, args.height, args.tile);
  const auto tiles = renders.tiles();
  const double pixels = static_cast<double>(args.width) * args.height;

  std::printf("method,target,mean_spp,relmse,tiles_with_passes,tiles\n");
  std::vector<std::pair<double, double>> uniform;  // spp -> relMSE
  for (uint32_t n = args.baseSpp; n <= args.maxSpp; n *= 2) {
    ImageBuffer image(args.width, args.height, outputChannels(scene));
    for (const auto& rect : tiles) paste(image, renders.pass(rect, 0, n).image, rect);
    const double error = compareImages(image, reference, args.excludeAbove).relMse;
    uniform.push_back({double(n), error});
    std::printf("uniform,,%u,%.6g,0,%zu\n", n, error, tiles.size());
  }
  std::vector<std::pair<double, Point>> adaptive;
  for (double target : args.targets) {
    ImageBuffer image(args.width, args.height, outputChannels(scene));
    double samples = 0;
    Point point;
    for (const auto& rect : tiles) {
      std::vector<scheduler::PassStatistics> stats;
      std::vector<scheduler::TilePass> passes;
      uint32_t start = 0, end = args.baseSpp;
      for (;;) {
        const Pass& pass = renders.pass(rect, start, end);
        stats.push_back({start, end, pass.statistics.relativeError});
        passes.push_back({&pass.image, end - start});
        const auto next = scheduler::nextSamplePass(stats, {target, args.maxSpp});
        if (!next) break;
        start = next->sampleStart;
        end = next->sampleEnd;
      }
      point.tilesWithPasses += passes.size() > 1;
      samples += double(end) * rect.width() * rect.height();
      paste(image, scheduler::mergeSamplePasses(passes), rect);
    }
    point.meanSpp = samples / pixels;
    point.relMse = compareImages(image, reference, args.excludeAbove).relMse;
    adaptive.push_back({target, point});
    std::printf("adaptive,%g,%.2f,%.6g,%d,%zu\n", target, point.meanSpp, point.relMse,
                point.tilesWithPasses, tiles.size());
  }
  // Uniform relMSE falls with spp: for "samples to reach", interpolate spp(relMSE) on the
  // points in order of increasing error.
  std::vector<std::pair<double, double>> sppForError;
  for (auto it = uniform.rbegin(); it != uniform.rend(); ++it)
    sppForError.push_back({it->second, it->first});
  std::printf(
      "\ntarget,adaptive_mean_spp,adaptive_relmse,uniform_relmse_same_spp,"
      "uniform_spp_same_relmse,sample_ratio\n");
  for (const auto& [target, point] : adaptive) {
    const double same = interpolate(uniform, point.meanSpp);
    // Below the uniform ladder's least error: not reached by it.
    const double needed = point.relMse < sppForError.front().first
                              ? std::nan("")
                              : interpolate(sppForError, point.relMse);
    std::printf("%g,%.2f,%.6g,%.6g,%.2f,%.2f\n", target, point.meanSpp, point.relMse, same, needed,
                needed / point.meanSpp);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
      return argv[++i];
    };
    if (flag == "--res") {
      const std::string res = value();
      if (std::sscanf(res.c_str(), "%dx%d", &args.width, &args.height) != 2)
        throw std::invalid_argument("--res: expected WxH");
    } else if (flag == "--reference") {
      args.reference = value();
    } else if (flag == "--reference-spp") {
      args.referenceSpp = std::stoul(value());
    } else if (flag == "--base-spp") {
      args.baseSpp = std::stoul(value());
    } else if (flag == "--max-spp") {
      args.maxSpp = std::stoul(value());
    } else if (flag == "--tile") {
      args.tile = std::stoi(value());
    } else if (flag == "--exclude-above") {
      args.excludeAbove = std::stod(value());
    } else if (flag == "--targets") {
      args.targets = parseList(value());
    } else if (flag == "--threads") {
      threads = std::stoi(value());
    } else if (args.scene.empty() && flag[0] != '-') {
      args.scene = flag;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", flag.c_str());
      return 2;
    }
  }
  if (args.scene.empty() || (args.reference.empty() && args.referenceSpp == 0)) {
    std::fprintf(stderr,
                 "usage: adaptive_vs_uniform SCENE --res WxH (--reference REF.exr | "
                 "--reference-spp N) [--base-spp 4] [--max-spp 256] [--tile 32] "
                 "[--exclude-above X] [--targets E1,E2,...] [--threads N]\n");
    return 2;
  }
  std::unique_ptr<tbb::global_control> control;
  if (threads > 0)
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    threads);
  return run(args);
}
