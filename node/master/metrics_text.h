#pragma once
// The master's metrics in Prometheus' text exposition format, read when asked: jobs, tasks and
// workers by state from the scheduler and the worker registry, the scheduler's counters, and
// the services' byte counts and assembly times (FarmMetrics).
#include <string>

namespace tessera::node {

class MasterCore;

std::string metricsText(MasterCore& core);

}  // namespace tessera::node
