#pragma once
// `--target-error E` and `--adaptive-max-spp N` of `tessera render`, `submit` and `plan`: the
// job's farm-level adaptive sampling (JobSpec.adaptive, scheduler/sample_pass_decision.h).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "tessera/v1/farm.pb.h"

namespace tessera::node {

struct AdaptiveOptions {
  std::optional<double> targetError;
  std::optional<uint32_t> maxSamplesPerPixel;
};

void addAdaptiveFlags(CLI::App& cmd, AdaptiveOptions& options);

// The spec's adaptive sampling, none without --target-error. Throws std::invalid_argument naming
// the flag (a target that is not a finite number > 0, a cap without a target).
std::optional<v1::AdaptiveSampling> adaptiveSampling(const AdaptiveOptions& options);

// What the target means for a job of `samplesPerPixel` first-pass samples, for `tessera plan`.
std::string describeAdaptiveSampling(const v1::AdaptiveSampling& adaptive,
                                     uint32_t samplesPerPixel);

}  // namespace tessera::node
