#pragma once
// Human-readable listings of `tessera status JOB --tasks` and `tessera workers`.
#include <cstdint>
#include <string>

#include "tessera/v1/farm.pb.h"

namespace tessera::node {

// One line per task ("task 7 tile 6 of frame 1 [64,32 96,64) done, 1 failed attempt"), then
// one indented line per attempt with its worker, outcome, duration and error.
std::string describeTasks(const v1::ListTasksResponse& listing);

// One line per worker: id, host, threads, state, tiles done, seconds since its last call,
// then its current tasks.
std::string describeWorkers(const v1::ListWorkersResponse& workers, int64_t nowUnixMs);

}  // namespace tessera::node
