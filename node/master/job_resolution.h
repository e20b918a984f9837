#pragma once
// Turns a client's JobSpec into the scheduler's JobRecord: every field checked against the
// scene rules and the farm's limits, overrides folded into the scene the workers will render.
#include <filesystem>

#include "node/common/farm_limits.h"
#include "scheduler/job_record.h"
#include "tessera/v1/farm.pb.h"

namespace tessera::node {

// Throws InvalidJob naming the field ("spec.output_pattern", "spec.scene.camera.width", ...).
scheduler::JobRecord resolveJob(const v1::JobSpec& spec, const FarmLimits& limits);

// Creates the job's output directories beneath `outputRoot`, never through a link. Throws
// ConfinedPathError naming spec.output_pattern when one cannot be made (a regular file in the
// way, permissions) or a frame's name is taken by something that is not a regular file.
void checkOutputLocation(const std::filesystem::path& outputRoot, const scheduler::JobRecord& job);

}  // namespace tessera::node
