#include "node/cli/farm_client.h"

#include <fmt/format.h>

#include "node/common/call_auth.h"
#include "node/common/credentials.h"

namespace tessera::node {
namespace {

void check(const grpc::Status& status, const char* call) {
  if (!status.ok())
    throw FarmCallError(status.error_code(), fmt::format("{}: {}", call, status.error_message()));
}

}  // namespace

FarmClient::FarmClient(const std::string& masterAddress, std::string clientToken,
                       const std::filesystem::path& rootCertificate)
    : token_(std::move(clientToken)),
      stub_(v1::JobService::NewStub(
          grpc::CreateChannel(masterAddress, channelCredentials(rootCertificate)))) {}

std::unique_ptr<grpc::ClientContext> FarmClient::context() const {
  auto context = std::make_unique<grpc::ClientContext>();
  addCallToken(*context, token_);
  return context;
}

std::string FarmClient::submit(const v1::JobSpec& spec) {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = spec;
  v1::SubmitJobResponse response;
  auto call = context();
  call->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  check(stub_->SubmitJob(call.get(), request, &response), "SubmitJob");
  return response.job_id();
}

v1::JobStatus FarmClient::status(const std::string& jobId) {
  v1::GetJobRequest request;
  request.set_job_id(jobId);
  v1::GetJobResponse response;
  auto call = context();
  check(stub_->GetJob(call.get(), request, &response), "GetJob");
  return response.status();
}

std::vector<v1::JobStatus> FarmClient::list(bool includeFinished) {
  v1::ListJobsRequest request;
  request.set_include_finished(includeFinished);
  v1::ListJobsResponse response;
  auto call = context();
  check(stub_->ListJobs(call.get(), request, &response), "ListJobs");
  return {response.jobs().begin(), response.jobs().end()};
}

v1::JobStatus FarmClient::cancel(const std::string& jobId) {
  v1::CancelJobRequest request;
  request.set_job_id(jobId);
  v1::CancelJobResponse response;
  auto call = context();
  check(stub_->CancelJob(call.get(), request, &response), "CancelJob");
  return response.status();
}

v1::JobStatus FarmClient::watch(const std::string& jobId, uint32_t minIntervalMs,
                                const std::function<void(const v1::JobStatus&)>& onEvent) {
  v1::WatchJobRequest request;
  request.set_job_id(jobId);
  request.set_min_interval_ms(minIntervalMs);
  auto call = context();
  auto reader = stub_->WatchJob(call.get(), request);
  v1::WatchJobResponse event;
  v1::JobStatus last;
  while (reader->Read(&event)) {
    last = event.status();
    if (onEvent) onEvent(last);
  }
  check(reader->Finish(), "WatchJob");
  return last;
}

std::string describeStatus(const v1::JobStatus& status) {
  std::string line =
      fmt::format("{} '{}' {} {}/{} tiles, {}/{} frames", status.job_id(), status.name(),
                  v1::JobState_Name(status.state()).substr(4), status.tiles_done(),
                  status.tiles_total(), status.frames_done(), status.frame_count());
  if (status.eta_seconds() > 0) line += fmt::format(", ETA {:.0f} s", status.eta_seconds());
  if (!status.error().empty()) line += ": " + status.error();
  return line;
}

}  // namespace tessera::node
