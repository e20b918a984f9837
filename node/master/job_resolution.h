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

}  // namespace tessera::node
