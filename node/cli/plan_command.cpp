// `tessera plan SCENE`: what the renderer will model for this scene, and why. It reads the
// scene's geometry (OBJ files included) but builds no BVH and solves no radiosity.
#include <fmt/format.h>

#include "node/cli/adaptive_options.h"
#include "node/cli/commands.h"
#include "node/cli/render_options.h"
#include "renderer/camera.h"
#include "renderer/render_plan.h"
#include "renderer/scene_files.h"
#include "renderer/scene_geometry.h"
#include "renderer/scene_loader.h"

namespace tessera::node {

void registerPlanCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string scene;
    int frame = 0;
    RenderOverrides overrides;
    AdaptiveOptions adaptive;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plan", "Print the render plan of a scene and the reasons");
  cmd->add_option("scene", args->scene, "Scene file")->required();
  cmd->add_option("--frame", args->frame, "Frame to plan");
  addRenderOverrideFlags(*cmd, args->overrides);
  addAdaptiveFlags(*cmd, args->adaptive);
  cmd->callback([args, &exitCode]() {
    v1::Scene scene = loadSceneFile(args->scene);
    applyOverrides(args->overrides, scene);
    auto root = std::filesystem::absolute(args->scene).parent_path();
    validateScene(scene, "scene");
    sceneFiles(scene, root);  // every file the scene names exists beneath its directory
    const ShutterInterval shutter = frameShutter(scene, args->frame);
    const SceneGeometry geometry = buildSceneGeometry(scene, root, shutter.open, shutter.close);
    const RenderPlan plan = planFrame(scene, args->frame, summarizeGeometry(scene, geometry));
    const Camera camera(scene.camera(), shutter.open, shutter.close);
    const EffectiveSettings s = effectiveSettings(scene);
    fmt::print("scene: {}\n", args->scene);
    fmt::print("image: {}x{}, {} samples per pixel (grid {}x{} per set){}, max depth {}\n",
               camera.width(), camera.height(), s.samplesPerPixel, s.pixelGrid, s.pixelGrid,
               s.adaptiveThreshold > 0 ? fmt::format(", adaptive up to {} at {}",
                                                     s.adaptiveMaxSamples, s.adaptiveThreshold)
                                       : std::string(", no adaptive subdivision"),
               s.maxDepth);
    if (const auto adaptive = adaptiveSampling(args->adaptive)) {
      fmt::print("{}\n", describeAdaptiveSampling(*adaptive, s.samplesPerPixel));
      if (s.adaptiveThreshold > 0)
        fmt::print(
            "adaptive sampling: the scene's per-pixel adaptive subdivision is off in "
            "sample passes (each pass renders exactly its samples)\n");
    }
    for (const auto& n : plan.notes) fmt::print("{}\n", n);
    for (const auto& w : geometry.warnings) fmt::print("warning: {}\n", w);
    exitCode = 0;
  });
}

}  // namespace tessera::node
