#include "node/master/job_resolution.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "node/common/invalid_job.h"
#include "node/master/job_frames.h"
#include "renderer/render_limits.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"
#include "renderer/util/confined_path.h"
#include "scheduler/output_pattern.h"
#include "scheduler/task_graph.h"

namespace tessera::node {
namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void checkShutter(double seconds, const char* field, const FarmLimits& limits) {
  if (!std::isfinite(seconds) || std::abs(seconds) > limits.maxShutterSeconds)
    throw InvalidJob(field, fmt::format("{} is outside [-{}, {}] seconds", seconds,
                                        limits.maxShutterSeconds, limits.maxShutterSeconds));
}

void checkPathComponents(const std::string& path, const char* field, const FarmLimits& limits) {
  for (const auto& part : std::filesystem::path(path))
    if (part.native().size() > limits.maxFileNameBytes)
      throw InvalidJob(field, fmt::format("the name '{}...' is {} bytes, the limit is {}",
                                          part.native().substr(0, 40), part.native().size(),
                                          limits.maxFileNameBytes));
}

// Frame numbers stay far from INT_MAX, so that frame arithmetic and padded names cannot
// overflow. The field named is where the number came from.
void checkFrameNumbers(const v1::JobSpec& spec, const std::vector<int>& frames,
                       const FarmLimits& limits) {
  const int bound = limits.maxFrameNumber;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i] >= -bound && frames[i] <= bound) continue;
    std::string field;
    if (spec.frames_size() > 0)
      field = fmt::format("spec.frames[{}]", i);
    else if (spec.has_frame_start())
      field = i == 0 ? "spec.frame_start" : "spec.frame_end";
    else
      field = i == 0 ? "spec.scene.timeline.frame_start" : "spec.scene.timeline.frame_end";
    throw InvalidJob(field, fmt::format("{} is outside [{}, {}]", frames[i], -bound, bound));
  }
}

// Farm-level adaptive sampling: a positive target, a variance to estimate it from (two samples
// at least), and a cap between the first pass and the render limits. Fills in the default cap.
void resolveAdaptive(v1::JobSpec& spec, uint32_t samplesPerPixel, const RenderLimits& limits) {
  v1::AdaptiveSampling& adaptive = *spec.mutable_adaptive();
  if (!std::isfinite(adaptive.target_error()) || adaptive.target_error() <= 0)
    throw InvalidJob("spec.adaptive.target_error",
                     fmt::format("{} must be a finite number > 0", adaptive.target_error()));
  const char* sppField = spec.has_samples_per_pixel() ? "spec.samples_per_pixel"
                                                      : "spec.scene.render.samples_per_pixel";
  if (samplesPerPixel < 2)
    throw InvalidJob(sppField, fmt::format("{} with adaptive sampling: at least 2 samples are "
                                           "needed to estimate a tile's variance",
                                           samplesPerPixel));
  if (adaptive.max_samples_per_pixel() == 0)
    adaptive.set_max_samples_per_pixel(static_cast<uint32_t>(
        std::min<uint64_t>(16ull * samplesPerPixel, limits.maxSamplesPerPixel)));
  if (adaptive.max_samples_per_pixel() < samplesPerPixel ||
      adaptive.max_samples_per_pixel() > limits.maxSamplesPerPixel)
    throw InvalidJob(
        "spec.adaptive.max_samples_per_pixel",
        fmt::format("{} is outside [{} (samples_per_pixel), {}]", adaptive.max_samples_per_pixel(),
                    samplesPerPixel, limits.maxSamplesPerPixel));
}

}  // namespace

void checkOutputLocation(const std::filesystem::path& outputRoot, const scheduler::JobRecord& job) {
  // The first and last frames' names cover every directory the pattern can make.
  for (const int frame : {job.frameStart, job.frameEnd})
    confinedOutputPath(outputRoot,
                       scheduler::framePath(job.spec.output_pattern(), frame, job.frameCount() > 1),
                       "spec.output_pattern");
}

scheduler::JobRecord resolveJob(const v1::JobSpec& spec, const FarmLimits& limits) {
  if (spec.name().size() > limits.maxJobNameBytes)
    throw InvalidJob("spec.name", fmt::format("is {} bytes, the limit is {}", spec.name().size(),
                                              limits.maxJobNameBytes));
  if (!spec.has_scene()) throw InvalidJob("spec.scene", "is required");
  if (spec.scene().ByteSizeLong() > limits.maxSceneBytes)
    throw InvalidJob("spec.scene", fmt::format("is {} bytes, the limit is {}",
                                               spec.scene().ByteSizeLong(), limits.maxSceneBytes));
  scheduler::JobRecord job;
  job.spec = spec;
  v1::Scene& scene = *job.spec.mutable_scene();

  // Overrides first, so the scene checks see what will be rendered.
  if (spec.has_fps()) {
    if (!(spec.fps() > 0)) throw InvalidJob("spec.fps", "must be > 0");
    scene.mutable_timeline()->set_fps(spec.fps());
  }
  if (spec.has_shutter_open()) {
    checkShutter(spec.shutter_open(), "spec.shutter_open", limits);
    scene.mutable_timeline()->set_shutter_open(spec.shutter_open());
  }
  if (spec.has_shutter_close()) {
    checkShutter(spec.shutter_close(), "spec.shutter_close", limits);
    scene.mutable_timeline()->set_shutter_close(spec.shutter_close());
  }
  checkShutter(scene.timeline().shutter_open(), "spec.scene.timeline.shutter_open", limits);
  checkShutter(scene.timeline().shutter_close(), "spec.scene.timeline.shutter_close", limits);
  if (scene.timeline().shutter_close() < scene.timeline().shutter_open())
    throw InvalidJob("spec.shutter_close", "must not be before shutter_open");
  if (spec.has_samples_per_pixel())
    scene.mutable_render()->set_samples_per_pixel(spec.samples_per_pixel());
  if (spec.has_tile_size()) scene.mutable_render()->set_tile_size(spec.tile_size());

  try {
    validateScene(scene, "spec.scene");
  } catch (const SceneError& error) {
    throw InvalidJob("spec.scene", error.what());
  }
  const std::vector<int> frames =
      resolveJobFrames(spec, scene.timeline(), static_cast<int>(limits.render.maxFrames));
  checkFrameNumbers(spec, frames, limits);
  job.frameStart = *std::min_element(frames.begin(), frames.end());
  job.frameEnd = *std::max_element(frames.begin(), frames.end());
  job.spec.mutable_frames()->Assign(frames.begin(), frames.end());
  job.spec.clear_frame_start();
  job.spec.clear_frame_end();
  // The limits count frames; an explicit list may be sparse, so it is checked by its size.
  const bool list = spec.frames_size() > 0;
  if (auto violation =
          findLimitViolation(scene, list ? 0 : job.frameStart,
                             list ? static_cast<int64_t>(frames.size()) - 1 : job.frameEnd,
                             limits.render, "spec.scene.")) {
    // Name the spec's own field where the value came from an override.
    std::string field = violation->field;
    if (field == "spec.scene.render.samples_per_pixel" && spec.has_samples_per_pixel())
      field = "spec.samples_per_pixel";
    else if (field == "spec.scene.render.tile_size" && spec.has_tile_size())
      field = "spec.tile_size";
    else if (field == "spec.scene.timeline.frame_end" && list)
      field = "spec.frames";
    else if (field == "spec.scene.timeline.frame_end" && spec.has_frame_start())
      field = "spec.frame_end";
    throw InvalidJob(field, violation->message);
  }

  const EffectiveSettings settings = effectiveSettings(scene);
  const auto& camera = scene.camera();
  job.width = static_cast<int>(camera.width());
  job.height = static_cast<int>(camera.height());
  job.tileSize = static_cast<int>(settings.tileSize);
  job.samplesPerPixel = settings.samplesPerPixel;
  if (spec.has_adaptive()) resolveAdaptive(job.spec, job.samplesPerPixel, limits.render);

  if (!endsWith(spec.output_pattern(), ".exr"))
    throw InvalidJob("spec.output_pattern", "'" + spec.output_pattern() + "' must end in .exr");
  // The longest names are those of the last frame (its number may have more digits).
  for (const int frame : {job.frameStart, job.frameEnd})
    checkPathComponents(scheduler::framePath(spec.output_pattern(), frame, job.frameCount() > 1),
                        "spec.output_pattern", limits);

  job.priority = spec.priority() == 0 ? 1 : spec.priority();
  if (job.priority > 100) throw InvalidJob("spec.priority", "must be in [1, 100]");
  job.maxAttempts = spec.max_attempts() == 0 ? 4 : static_cast<int>(spec.max_attempts());
  if (job.maxAttempts > 20) throw InvalidJob("spec.max_attempts", "must be in [1, 20]");
  job.channels = outputChannels(scene);
  return job;
}

}  // namespace tessera::node
