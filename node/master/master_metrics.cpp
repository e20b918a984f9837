#include "node/master/master_metrics.h"

#include <CivetServer.h>
#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>
#include <prometheus/text_serializer.h>

#include <cstring>
#include <map>
#include <stdexcept>

#include "node/master/master_core.h"

namespace tessera::node {
namespace {

prometheus::MetricFamily family(const std::string& name, const std::string& help,
                                prometheus::MetricType type) {
  prometheus::MetricFamily result;
  result.name = name;
  result.help = help;
  result.type = type;
  return result;
}

void add(prometheus::MetricFamily& to, double value,
         std::map<std::string, std::string> labels = {}) {
  prometheus::ClientMetric metric;
  for (const auto& [name, labelValue] : labels) metric.label.push_back({name, labelValue});
  if (to.type == prometheus::MetricType::Counter)
    metric.counter.value = value;
  else
    metric.gauge.value = value;
  to.metric.push_back(std::move(metric));
}

std::string stateName(v1::JobState state) {
  std::string name = v1::JobState_Name(state);
  if (name.rfind("JOB_", 0) == 0) name = name.substr(4);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

}  // namespace

// Read from the scheduler at scrape time, so nothing else has to keep them up to date.
class MasterMetrics::SchedulerGauges : public prometheus::Collectable {
 public:
  explicit SchedulerGauges(MasterCore& core) : core_(core) {}

  std::vector<prometheus::MetricFamily> Collect() const override {
    using prometheus::MetricType;
    auto jobs = family("tessera_jobs", "Jobs the master knows, by state", MetricType::Gauge);
    auto tasks =
        family("tessera_tile_tasks", "Tile tasks of unended jobs, by state", MetricType::Gauge);
    std::map<v1::JobState, int> byState;
    for (int s = v1::JOB_QUEUED; s <= v1::JOB_PAUSED; ++s) byState[v1::JobState(s)] = 0;
    double queued = 0, leased = 0, done = 0;
    for (const auto& job : core_.scheduler().list(true)) {
      ++byState[job.state()];
      leased += job.tasks_running();
      done += static_cast<double>(job.tiles_done());
      const bool ended = job.state() == v1::JOB_DONE || job.state() == v1::JOB_FAILED ||
                         job.state() == v1::JOB_CANCELLED;
      if (!ended)
        queued += static_cast<double>(job.tiles_total() - job.tiles_done()) - job.tasks_running();
    }
    for (const auto& [state, count] : byState) add(jobs, count, {{"state", stateName(state)}});
    add(tasks, queued, {{"state", "queued"}});
    add(tasks, leased, {{"state", "leased"}});
    add(tasks, done, {{"state", "done"}});

    auto workers = family("tessera_workers", "Workers heard from, by state", MetricType::Gauge);
    std::map<std::string, int> workerStates{{"idle", 0}, {"busy", 0}, {"lost", 0}};
    const int64_t lostAfter = core_.options().scheduling.leaseDurationMs;
    for (const auto& worker : core_.workers().list(core_.scheduler(), core_.nowMs(), lostAfter)) {
      if (worker.state() == v1::WORKER_IDLE) ++workerStates["idle"];
      if (worker.state() == v1::WORKER_BUSY) ++workerStates["busy"];
      if (worker.state() == v1::WORKER_LOST) ++workerStates["lost"];
    }
    for (const auto& [state, count] : workerStates) add(workers, count, {{"state", state}});

    // Tiles each worker delivered since this master started: only ever grows, so a counter
    // (rate() gives tiles per second).
    auto tiles = family("tessera_tiles_accepted", "Tiles accepted since the master started",
                        MetricType::Counter);
    double accepted = 0;
    for (const auto& [worker, activity] : core_.scheduler().workerActivity())
      accepted += static_cast<double>(activity.tilesDone);
    add(tiles, accepted);
    return {std::move(jobs), std::move(tasks), std::move(workers), std::move(tiles)};
  }

 private:
  MasterCore& core_;
};

class MasterMetrics::Handler : public CivetHandler {
 public:
  explicit Handler(const MasterMetrics& metrics) : metrics_(metrics) {}

  bool handleGet(CivetServer*, mg_connection* connection) override {
    if (!metrics_.bearerToken_.empty()) {
      const char* header = mg_get_header(connection, "Authorization");
      const std::string expected = "Bearer " + metrics_.bearerToken_;
      if (header == nullptr || !sameBytes(header, expected)) {
        const char* body = "401 Unauthorized: send Authorization: Bearer <client token>\n";
        mg_printf(connection,
                  "HTTP/1.1 401 Unauthorized\r\nWWW-Authenticate: Bearer\r\n"
                  "Content-Type: text/plain\r\nContent-Length: %zu\r\nConnection: close\r\n\r\n%s",
                  std::strlen(body), body);
        return true;
      }
    }
    const std::string body = metrics_.render();
    mg_printf(connection,
              "HTTP/1.1 200 OK\r\nContent-Type: text/plain; version=0.0.4\r\n"
              "Content-Length: %zu\r\nConnection: close\r\n\r\n",
              body.size());
    mg_write(connection, body.data(), body.size());
    return true;
  }

 private:
  // Compares without stopping at the first difference, so timing does not reveal the token.
  static bool sameBytes(const std::string& given, const std::string& expected) {
    if (given.size() != expected.size()) return false;
    unsigned char difference = 0;
    for (size_t i = 0; i < given.size(); ++i)
      difference |= static_cast<unsigned char>(given[i] ^ expected[i]);
    return difference == 0;
  }

  const MasterMetrics& metrics_;
};

MasterMetrics::MasterMetrics(MasterCore& core, const std::string& address, std::string bearerToken)
    : core_(core),
      bearerToken_(std::move(bearerToken)),
      registry_(std::make_shared<prometheus::Registry>()),
      gauges_(std::make_shared<SchedulerGauges>(core)) {
  assemblySeconds_ = &prometheus::BuildHistogram()
                          .Name("tessera_frame_assembly_seconds")
                          .Help("Time to assemble one finished frame from its tiles")
                          .Register(*registry_)
                          .Add({}, prometheus::Histogram::BucketBoundaries{0.01, 0.05, 0.1, 0.25,
                                                                           0.5, 1, 2.5, 5, 10, 30});
  handler_ = std::make_unique<Handler>(*this);
  try {
    server_ = std::make_unique<CivetServer>(
        std::vector<std::string>{"listening_ports", address, "num_threads", "2"});
  } catch (const CivetException& error) {
    throw std::runtime_error("master: cannot serve metrics on " + address + ": " + error.what());
  }
  server_->addHandler("/metrics", handler_.get());
  const auto ports = server_->getListeningPorts();
  if (ports.empty()) throw std::runtime_error("master: cannot serve metrics on " + address);
  port_ = ports.front();
}

MasterMetrics::~MasterMetrics() {
  if (server_) server_->close();  // no handler runs once this returns
}

std::string MasterMetrics::render() const {
  auto families = gauges_->Collect();
  for (auto& family : registry_->Collect()) families.push_back(std::move(family));
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace tessera::node
