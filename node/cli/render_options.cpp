#include "node/cli/render_options.h"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

#include "node/tradeoff/quality_presets.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {
v1::Vec3 parseVec3(const std::string& flag, const std::string& text) {
  std::stringstream ss(text);
  double v[3];
  char comma;
  if (!(ss >> v[0] >> comma >> v[1] >> comma >> v[2]) || !ss.eof())
    throw std::invalid_argument(fmt::format("{}: expected X,Y,Z (got '{}')", flag, text));
  v1::Vec3 out;
  out.set_x(v[0]);
  out.set_y(v[1]);
  out.set_z(v[2]);
  return out;
}
}  // namespace

void addRenderOverrideFlags(CLI::App& cmd, RenderOverrides& o) {
  cmd.add_option("--quality", o.quality,
                 "Preset draft, preview, final or reference (explicit flags override it)")
      ->check(CLI::IsMember(qualityPresetNames()));
  cmd.add_option("--spp", o.spp, "Samples per pixel (overrides the scene)")
      ->check(CLI::Range(1u, 1u << 20));
  cmd.add_option("--integrator", o.integrator, "distributed, path, radiosity, hybrid or auto")
      ->check(CLI::IsMember({"distributed", "path", "radiosity", "hybrid", "auto"}));
  cmd.add_option("--max-depth", o.maxDepth, "Maximum number of bounces");
  cmd.add_option("--res", o.resolution, "Image size WxH");
  cmd.add_option("--seed", o.seed, "Seed of every random number");
  cmd.add_option("--tile-size", o.tileSize, "Tile side in pixels")->check(CLI::Range(1u, 65536u));
  cmd.add_option("--look-from", o.lookFrom, "Camera position X,Y,Z");
  cmd.add_option("--look-at", o.lookAt, "Camera target X,Y,Z");
  cmd.add_option("--up", o.up, "Camera up vector X,Y,Z");
  cmd.add_option("--fov", o.fov, "Vertical field of view in degrees");
}

void applyOverrides(const RenderOverrides& o, v1::Scene& scene) {
  if (!o.quality.empty()) applyQualityPreset(qualityPreset(o.quality), scene);
  auto* r = scene.mutable_render();
  if (o.spp) r->set_samples_per_pixel(*o.spp);
  if (!o.integrator.empty()) {
    static const std::map<std::string, v1::Integrator> kinds = {
        {"auto", v1::INTEGRATOR_AUTO},
        {"distributed", v1::INTEGRATOR_DISTRIBUTED},
        {"path", v1::INTEGRATOR_PATH},
        {"radiosity", v1::INTEGRATOR_RADIOSITY},
        {"hybrid", v1::INTEGRATOR_HYBRID}};
    r->set_integrator(kinds.at(o.integrator));
  }
  if (o.maxDepth) r->set_max_depth(*o.maxDepth);
  if (o.seed) r->set_seed(*o.seed);
  if (o.tileSize) r->set_tile_size(*o.tileSize);
  auto* cam = scene.mutable_camera();
  if (!o.resolution.empty()) {
    unsigned w = 0, h = 0;
    char x = 0;
    std::stringstream ss(o.resolution);
    if (!(ss >> w >> x >> h) || x != 'x' || !ss.eof() || w < 1 || h < 1 || w > 65536 || h > 65536)
      throw std::invalid_argument(
          fmt::format("--res: expected WxH with sides in [1, 65536] (got '{}')", o.resolution));
    cam->set_width(w);
    cam->set_height(h);
  }
  if (!o.lookFrom.empty()) *cam->mutable_position() = parseVec3("--look-from", o.lookFrom);
  if (!o.lookAt.empty()) *cam->mutable_look_at() = parseVec3("--look-at", o.lookAt);
  if (!o.up.empty()) *cam->mutable_up() = parseVec3("--up", o.up);
  if (o.fov) cam->set_fov_degrees(*o.fov);
  validateScene(scene, "command line");
}

}  // namespace tessera::node
