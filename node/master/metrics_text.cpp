#include "node/master/metrics_text.h"

#include <prometheus/metric_family.h>
#include <prometheus/text_serializer.h>

#include <cctype>
#include <limits>
#include <map>
#include <vector>

#include "node/master/master_core.h"

namespace tessera::node {
namespace {

using prometheus::MetricType;
using Labels = std::vector<prometheus::ClientMetric::Label>;

prometheus::MetricFamily family(const std::string& name, const std::string& help, MetricType type) {
  prometheus::MetricFamily result;
  result.name = name;
  result.help = help;
  result.type = type;
  return result;
}

void add(prometheus::MetricFamily& to, double value, Labels labels = {}) {
  prometheus::ClientMetric metric;
  metric.label = std::move(labels);
  if (to.type == MetricType::Counter)
    metric.counter.value = value;
  else
    metric.gauge.value = value;
  to.metric.push_back(std::move(metric));
}

prometheus::MetricFamily counter(const std::string& name, const std::string& help, uint64_t value) {
  auto result = family(name, help, MetricType::Counter);
  add(result, static_cast<double>(value));
  return result;
}

// An enum value's proto name as a label: JOB_QUEUED -> "queued", WORKER_LOST -> "lost".
std::string label(const std::string& protoName) {
  std::string name = protoName.substr(protoName.find('_') + 1);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

// Ready tasks are exported as "queued": waiting for a worker (or for their retry backoff).
std::string taskStateLabel(scheduler::TaskState state) {
  return state == scheduler::TaskState::Ready ? "queued" : scheduler::toString(state);
}

prometheus::MetricFamily jobsByState(const scheduler::Scheduler& scheduler) {
  std::map<int, int> byState;
  for (int s = v1::JobState_MIN + 1; s <= v1::JobState_MAX; ++s)
    if (v1::JobState_IsValid(s)) byState[s] = 0;
  for (const auto& job : scheduler.list(true)) ++byState[job.state()];
  auto jobs = family("tessera_jobs", "Jobs the master remembers, by state", MetricType::Gauge);
  for (const auto& [state, count] : byState)
    add(jobs, count, {{"state", label(v1::JobState_Name(v1::JobState(state)))}});
  return jobs;
}

prometheus::MetricFamily tasksByState(const scheduler::Scheduler& scheduler) {
  using scheduler::TaskKind;
  using scheduler::TaskState;
  // Every (kind, state) of tile and assembly tasks appears, zero or not, so that a query
  // finds the series before the first job; other kinds appear once they exist.
  scheduler::TaskCounts counts;
  for (TaskKind kind : {TaskKind::Tile, TaskKind::Assembly})
    for (TaskState state : {TaskState::Waiting, TaskState::Ready, TaskState::Leased,
                            TaskState::Done, TaskState::Failed})
      counts[{kind, state}] = 0;
  for (const auto& [key, count] : scheduler.taskCounts()) counts[key] = count;
  auto tasks =
      family("tessera_tasks", "Tasks by kind and state (of ended jobs, only done and failed ones)",
             MetricType::Gauge);
  for (const auto& [key, count] : counts)
    add(tasks, static_cast<double>(count),
        {{"kind", scheduler::toString(key.first)}, {"state", taskStateLabel(key.second)}});
  return tasks;
}

prometheus::MetricFamily workersByState(MasterCore& core) {
  std::map<int, int> byState;
  for (int s = v1::WorkerState_MIN + 1; s <= v1::WorkerState_MAX; ++s)
    if (v1::WorkerState_IsValid(s)) byState[s] = 0;
  const int64_t lostAfter = core.options().scheduling.leaseDurationMs;
  for (const auto& worker : core.workers().list(core.scheduler(), core.nowMs(), lostAfter))
    ++byState[worker.state()];
  auto workers = family("tessera_workers", "Workers heard from since the master started, by state",
                        MetricType::Gauge);
  for (const auto& [state, count] : byState)
    add(workers, count, {{"state", label(v1::WorkerState_Name(v1::WorkerState(state)))}});
  return workers;
}

prometheus::MetricFamily assemblyHistogram(const FarmMetrics::Histogram& histogram) {
  auto result = family("tessera_frame_assembly_seconds",
                       "Time to assemble one frame from its finished tiles and write it",
                       MetricType::Histogram);
  prometheus::ClientMetric metric;
  metric.histogram.sample_count = histogram.count;
  metric.histogram.sample_sum = histogram.sum;
  for (size_t i = 0; i < FarmMetrics::kAssemblyBuckets.size(); ++i)
    metric.histogram.bucket.push_back({histogram.cumulative[i], FarmMetrics::kAssemblyBuckets[i]});
  metric.histogram.bucket.push_back({histogram.count, std::numeric_limits<double>::infinity()});
  result.metric.push_back(std::move(metric));
  return result;
}

}  // namespace

std::string metricsText(MasterCore& core) {
  const scheduler::Scheduler& scheduler = core.scheduler();
  const scheduler::SchedulerCounters counts = scheduler.counters();
  const FarmMetrics::Snapshot farm = core.metrics().snapshot();
  std::vector<prometheus::MetricFamily> families;
  families.push_back(jobsByState(scheduler));
  families.push_back(tasksByState(scheduler));
  families.push_back(workersByState(core));
  families.push_back(counter("tessera_tiles_accepted_total",
                             "Tile results accepted since the master started (rate(): tiles/s)",
                             counts.tilesAccepted));
  families.push_back(counter("tessera_lease_expiries_total",
                             "Leases that ran out with no result and no heartbeat",
                             counts.leaseExpiries));
  families.push_back(counter("tessera_task_failed_attempts_total",
                             "Attempts charged to their task: failures and lost leases",
                             counts.failedAttempts));
  families.push_back(counter("tessera_task_retries_total",
                             "Failed attempts whose task went back to the queue", counts.retries));
  families.push_back(counter("tessera_tasks_failed_total",
                             "Tasks that ran out of attempts (their job failed)",
                             counts.tasksFailed));
  auto uploaded =
      family("tessera_uploaded_bytes_total",
             "Bytes received in uploads: tile results and scene assets", MetricType::Counter);
  add(uploaded, static_cast<double>(farm.tileBytesUploaded), {{"kind", "tile"}});
  add(uploaded, static_cast<double>(farm.assetBytesUploaded), {{"kind", "asset"}});
  families.push_back(std::move(uploaded));
  families.push_back(counter("tessera_fetched_bytes_total",
                             "Bytes of finished frames and previews sent to clients (FetchOutput)",
                             farm.outputBytesFetched));
  families.push_back(assemblyHistogram(farm.assemblySeconds));
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace tessera::node
