#include "node/cli/farm_client.h"

#include <fmt/format.h>

#include <algorithm>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>

#include "node/common/call_auth.h"
#include "node/common/credentials.h"
#include "node/common/farm_limits.h"

namespace tessera::node {
namespace {

void check(const grpc::Status& status, const char* call) {
  if (!status.ok())
    throw FarmCallError(status.error_code(), fmt::format("{}: {}", call, status.error_message()));
}

grpc::ChannelArguments clientChannelArguments() {
  grpc::ChannelArguments arguments;
  // A scene up to the master's scene limit goes in one SubmitJob.
  arguments.SetMaxSendMessageSize(maxMessageBytes(FarmLimits{}));
  arguments.SetMaxReceiveMessageSize(maxMessageBytes(FarmLimits{}));
  return arguments;
}

}  // namespace

FarmClient::FarmClient(const std::string& masterAddress, std::string clientToken,
                       const std::filesystem::path& rootCertificate)
    : token_(std::move(clientToken)),
      stub_(v1::JobService::NewStub(grpc::CreateCustomChannel(
          masterAddress, channelCredentials(rootCertificate), clientChannelArguments()))) {}

std::unique_ptr<grpc::ClientContext> FarmClient::context() const {
  auto context = std::make_unique<grpc::ClientContext>();
  addCallToken(*context, token_);
  context->set_deadline(std::chrono::system_clock::now() + callTimeout_);
  return context;
}

std::string FarmClient::submit(const v1::JobSpec& spec) {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = spec;
  v1::SubmitJobResponse response;
  auto call = context();
  // Submitting hashes the job's assets on the master: more time than a status call.
  call->set_deadline(std::chrono::system_clock::now() +
                     std::max<std::chrono::milliseconds>(callTimeout_, std::chrono::seconds(60)));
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
  std::vector<v1::JobStatus> jobs;
  do {
    v1::ListJobsResponse response;
    auto call = context();
    check(stub_->ListJobs(call.get(), request, &response), "ListJobs");
    jobs.insert(jobs.end(), response.jobs().begin(), response.jobs().end());
    request.set_page_token(response.next_page_token());
  } while (!request.page_token().empty());
  return jobs;
}

v1::JobStatus FarmClient::cancel(const std::string& jobId) {
  v1::CancelJobRequest request;
  request.set_job_id(jobId);
  v1::CancelJobResponse response;
  auto call = context();
  check(stub_->CancelJob(call.get(), request, &response), "CancelJob");
  return response.status();
}

v1::JobStatus FarmClient::retry(const std::string& jobId) {
  v1::RetryJobRequest request;
  request.set_job_id(jobId);
  v1::RetryJobResponse response;
  auto call = context();
  check(stub_->RetryJob(call.get(), request, &response), "RetryJob");
  return response.status();
}

v1::JobStatus FarmClient::pause(const std::string& jobId) {
  v1::PauseJobRequest request;
  request.set_job_id(jobId);
  v1::PauseJobResponse response;
  auto call = context();
  check(stub_->PauseJob(call.get(), request, &response), "PauseJob");
  return response.status();
}

v1::JobStatus FarmClient::resume(const std::string& jobId) {
  v1::ResumeJobRequest request;
  request.set_job_id(jobId);
  v1::ResumeJobResponse response;
  auto call = context();
  check(stub_->ResumeJob(call.get(), request, &response), "ResumeJob");
  return response.status();
}

v1::RequeueResponse FarmClient::requeue(const std::string& jobId, std::optional<int> frame,
                                        std::optional<uint32_t> tile,
                                        std::optional<uint64_t> taskId) {
  v1::RequeueRequest request;
  request.set_job_id(jobId);
  if (frame) request.set_frame(*frame);
  if (tile) request.set_tile(*tile);
  if (taskId) request.set_task_id(*taskId);
  v1::RequeueResponse response;
  auto call = context();
  check(stub_->Requeue(call.get(), request, &response), "Requeue");
  return response;
}

v1::JobStatus FarmClient::setPriority(const std::string& jobId, uint32_t priority) {
  v1::SetPriorityRequest request;
  request.set_job_id(jobId);
  request.set_priority(priority);
  v1::SetPriorityResponse response;
  auto call = context();
  check(stub_->SetPriority(call.get(), request, &response), "SetPriority");
  return response.status();
}

v1::ListTasksResponse FarmClient::tasks(const std::string& jobId, std::optional<int> frame,
                                        bool onlyTroubled) {
  v1::ListTasksRequest request;
  request.set_job_id(jobId);
  if (frame) request.set_frame(*frame);
  request.set_only_troubled(onlyTroubled);
  v1::ListTasksResponse response;
  auto call = context();
  check(stub_->ListTasks(call.get(), request, &response), "ListTasks");
  return response;
}

v1::ListWorkersResponse FarmClient::workers() {
  v1::ListWorkersResponse response;
  auto call = context();
  check(stub_->ListWorkers(call.get(), v1::ListWorkersRequest(), &response), "ListWorkers");
  return response;
}

std::vector<v1::OutputFile> FarmClient::listOutputs(const std::string& jobId) {
  v1::ListOutputsRequest request;
  request.set_job_id(jobId);
  v1::ListOutputsResponse response;
  auto call = context();
  check(stub_->ListOutputs(call.get(), request, &response), "ListOutputs");
  return {response.files().begin(), response.files().end()};
}

uint64_t FarmClient::fetchOutput(const std::string& jobId, const std::string& path, uint64_t offset,
                                 const std::function<void(const std::string&)>& onChunk) {
  v1::FetchOutputRequest request;
  request.set_job_id(jobId);
  request.set_path(path);
  request.set_offset(offset);
  auto call = context();
  // A frame streams for longer than a status call takes.
  call->set_deadline(std::chrono::system_clock::now() +
                     std::max<std::chrono::milliseconds>(callTimeout_, std::chrono::minutes(10)));
  auto reader = stub_->FetchOutput(call.get(), request);
  v1::FetchOutputResponse message;
  uint64_t total = 0;
  bool first = true;
  try {
    while (reader->Read(&message)) {
      if (first) total = message.total_bytes();
      first = false;
      onChunk(message.chunk());
    }
  } catch (...) {
    call->TryCancel();  // the file could not be written: stop the stream
    reader->Finish();
    throw;
  }
  check(reader->Finish(), "FetchOutput");
  return total;
}

std::vector<std::string> FarmClient::findMissingAssets(const std::vector<std::string>& hashes) {
  v1::FindMissingAssetsRequest request;
  for (const auto& hash : hashes) request.add_content_hashes(hash);
  v1::FindMissingAssetsResponse response;
  auto call = context();
  check(stub_->FindMissingAssets(call.get(), request, &response), "FindMissingAssets");
  return {response.missing().begin(), response.missing().end()};
}

void FarmClient::uploadAsset(const std::string& contentHash, const std::filesystem::path& file,
                             uint64_t size) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
  auto call = context();
  call->set_deadline(std::chrono::system_clock::now() +
                     std::max<std::chrono::milliseconds>(callTimeout_, std::chrono::minutes(10)));
  v1::UploadAssetResponse response;
  auto writer = stub_->UploadAsset(call.get(), &response);
  v1::UploadAssetRequest message;
  message.set_content_hash(contentHash);
  message.set_total_bytes(size);
  std::string buffer(kChunkBytes, '\0');
  bool first = true;
  while (stream || first) {
    stream.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    message.set_chunk(buffer.data(), static_cast<size_t>(stream.gcount()));
    if (!writer->Write(message)) break;  // refused: Finish says why
    message.Clear();
    first = false;
  }
  writer->WritesDone();
  check(writer->Finish(), "UploadAsset");
}

v1::JobStatus FarmClient::watch(const std::string& jobId, uint32_t minIntervalMs,
                                const std::function<void(const v1::JobStatus&)>& onEvent) {
  v1::WatchJobRequest request;
  request.set_job_id(jobId);
  request.set_min_interval_ms(minIntervalMs);
  auto call = std::make_unique<grpc::ClientContext>();
  addCallToken(*call, token_);
  // The stream may last for hours, so it has no overall deadline; instead a watchdog cancels it
  // when the master (which sends an event at least every 10 s) falls silent.
  const auto silence = callTimeout_ + std::chrono::milliseconds(minIntervalMs);
  std::mutex mutex;
  std::condition_variable wake;
  auto lastWord = std::chrono::steady_clock::now();
  bool finished = false, silent = false;
  std::thread watchdog([&] {
    std::unique_lock lock(mutex);
    while (!finished) {
      if (std::chrono::steady_clock::now() - lastWord >= silence) {
        silent = true;
        call->TryCancel();
        return;
      }
      wake.wait_until(lock, lastWord + silence);
    }
  });
  auto stopWatchdog = [&] {
    {
      std::lock_guard lock(mutex);
      finished = true;
    }
    wake.notify_all();
    watchdog.join();
  };
  v1::WatchJobResponse event;
  v1::JobStatus last;
  grpc::Status status;
  try {
    auto reader = stub_->WatchJob(call.get(), request);
    while (reader->Read(&event)) {
      {
        std::lock_guard lock(mutex);
        lastWord = std::chrono::steady_clock::now();
      }
      last = event.status();
      if (onEvent) onEvent(last);
    }
    status = reader->Finish();
  } catch (...) {
    call->TryCancel();
    stopWatchdog();
    throw;
  }
  stopWatchdog();
  if (silent)
    throw FarmCallError(grpc::StatusCode::DEADLINE_EXCEEDED,
                        fmt::format("WatchJob: no word from the master in {} ms", silence.count()));
  check(status, "WatchJob");
  return last;
}

std::string describeStatus(const v1::JobStatus& status) {
  std::string line =
      fmt::format("{} '{}' {} {}/{} tiles, {}/{} frames", status.job_id(), status.name(),
                  v1::JobState_Name(status.state()).substr(4), status.tiles_done(),
                  status.tiles_total(), status.frames_done(), status.frame_count());
  if (status.sample_passes() > 0)
    line += fmt::format(", {}/{} adaptive sample passes", status.sample_passes_done(),
                        status.sample_passes());
  // The ETA is the tile rate since the first lease, so a paused job's only grows; PAUSED says it.
  if (status.eta_seconds() > 0 && status.state() != v1::JOB_PAUSED)
    line += fmt::format(", ETA {:.0f} s", status.eta_seconds());
  for (const auto& solve : status.radiosity()) {
    if (solve.done()) continue;
    line += fmt::format("; radiosity (frames {}-{}): round {}, unshot {:.3g}% (stops at {:.3g}%)",
                        solve.first_frame(), solve.last_frame(), solve.rounds(),
                        100.0 * solve.unshot_fraction(), 100.0 * solve.threshold());
    if (solve.rounds_left_estimate() >= 0)
      line += fmt::format(", ~{:.0f} rounds left", solve.rounds_left_estimate());
  }
  if (!status.error().empty()) line += ": " + status.error();
  return line;
}

}  // namespace tessera::node
