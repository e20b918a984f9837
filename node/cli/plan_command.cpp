// `tessera plan SCENE`: what the renderer will model for this scene, and why.
#include <fmt/format.h>

#include "node/cli/commands.h"
#include "node/cli/render_options.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"

namespace tessera::node {

void registerPlanCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string scene;
    int frame = 0;
    RenderOverrides overrides;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plan", "Print the render plan of a scene and the reasons");
  cmd->add_option("scene", args->scene, "Scene file")->required();
  cmd->add_option("--frame", args->frame, "Frame to plan");
  addRenderOverrideFlags(*cmd, args->overrides);
  cmd->callback([args, &exitCode]() {
    v1::Scene scene = loadSceneFile(args->scene);
    applyOverrides(args->overrides, scene);
    auto root = std::filesystem::absolute(args->scene).parent_path();
    auto frame = planFrame(scene, root, args->frame);  // radiosity estimated, not solved
    const auto& s = frame->settings();
    fmt::print("scene: {}\n", args->scene);
    fmt::print("image: {}x{}, {} samples per pixel (grid {}x{} per set){}, max depth {}\n",
               frame->camera().width(), frame->camera().height(), s.samplesPerPixel, s.pixelGrid,
               s.pixelGrid,
               s.adaptiveThreshold > 0 ? fmt::format(", adaptive up to {} at {}",
                                                     s.adaptiveMaxSamples, s.adaptiveThreshold)
                                       : std::string(", no adaptive subdivision"),
               s.maxDepth);
    for (const auto& n : frame->plan().notes) fmt::print("{}\n", n);
    for (const auto& w : frame->warnings()) fmt::print("warning: {}\n", w);
    exitCode = 0;
  });
}

}  // namespace tessera::node
