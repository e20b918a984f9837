// Job control over real gRPC on 127.0.0.1: a paused job leases nothing while another job
// proceeds (also across a master restart) and after resume ends with byte-identical frames;
// requeue renders exactly the chosen tile again and the frame stays byte-identical; the workers
// list and the task history show what happened; bad requests name the field and the CLI exits
// non-zero; --json prints the API's messages; the master serves gRPC server reflection.
#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>
#include <sstream>

#include "farm_fixture.h"
#include "tests/support/run_command.h"
#include "worker_calls.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;
using testing::PatternBackend;

// Waits (bounded) for `condition`, which the master makes true in the background.
bool eventually(const std::function<bool()>& condition) {
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > giveUp) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

ino_t inodeOf(const std::filesystem::path& file) {
  struct stat info {};
  return ::stat(file.c_str(), &info) == 0 ? info.st_ino : 0;
}

std::string clientFlags(const FarmHarness& farm) {
  return fmt::format("--master {} --token {}", farm.address(), farm.options.clientToken);
}

// The gRPC status code of a client call, OK when it succeeded; `message` gets the error text.
grpc::StatusCode codeOf(const std::function<void()>& call, std::string* message = nullptr) {
  try {
    call();
  } catch (const FarmCallError& error) {
    if (message) *message = error.what();
    return error.code;
  }
  return grpc::StatusCode::OK;
}

TEST(FarmJobControl, APausedJobLeasesNothingWhileAnotherProceedsThenFinishesAfterResume) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  const std::string paused = client.submit(testing::smallJob("paused/shot.####.exr", 2));
  EXPECT_EQ(client.pause(paused).state(), v1::JOB_PAUSED);
  const std::string other = client.submit(testing::smallJob("other/shot.####.exr", 2));
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(2, backend);
  ASSERT_EQ(farm.waitForJob(other).state(), v1::JOB_DONE);
  v1::JobStatus status = client.status(paused);
  EXPECT_EQ(status.state(), v1::JOB_PAUSED);
  EXPECT_EQ(status.tiles_done(), 0u);
  EXPECT_EQ(status.tasks_running(), 0u);
  EXPECT_EQ(backend->renders.load(), 24) << "only the other job's tiles were rendered";

  // A restarted master keeps the job paused, with workers asking for work.
  farm.stopWorkers();
  farm.stopping = false;
  farm.master.reset();
  farm.startMaster();
  farm.startWorkers(2, backend);
  EXPECT_EQ(client.status(paused).state(), v1::JOB_PAUSED);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // several lease polls
  EXPECT_EQ(client.status(paused).tiles_done(), 0u);
  EXPECT_EQ(backend->renders.load(), 24);

  EXPECT_EQ(client.resume(paused).state(), v1::JOB_QUEUED);
  status = farm.waitForJob(paused);
  ASSERT_EQ(status.state(), v1::JOB_DONE) << status.error();
  EXPECT_EQ(backend->renders.load(), 48);
  for (int frame = 1; frame <= 2; ++frame) {
    const std::string name = fmt::format("shot.{:04}.exr", frame);
    const std::string bytes = testing::fileBytes(farm.options.outputRoot / "paused" / name);
    ASSERT_FALSE(bytes.empty()) << name;
    EXPECT_EQ(bytes, testing::fileBytes(farm.options.outputRoot / "other" / name)) << name;
  }
}

TEST(FarmJobControl, RequeueRendersExactlyThatTileAndTheFrameStaysByteIdentical) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  testing::WorkerCalls calls(farm.address());
  const testing::Caller worker = calls.registered(farm.options.workerToken);
  const std::string id = client.submit(testing::smallJob("requeue/shot.####.exr", 2));
  auto leaseAndDeliver = [&](uint32_t waitMs = 2000) -> std::optional<v1::TaskAssignment> {
    v1::LeaseTaskResponse leased;
    const grpc::Status status = calls.lease(worker, worker.workerId, &leased, waitMs);
    EXPECT_TRUE(status.ok()) << status.error_message();
    if (!leased.has_task()) return std::nullopt;
    const grpc::Status uploaded =
        calls.upload(worker, leased.task().lease_id(), testing::patternTileExr(leased.task()));
    EXPECT_TRUE(uploaded.ok()) << uploaded.error_message();
    return leased.task();
  };
  // Frame 1's twelve tiles, then its assembly.
  for (int i = 0; i < 12; ++i) {
    auto task = leaseAndDeliver();
    ASSERT_TRUE(task);
    ASSERT_EQ(task->frame(), 1);
  }
  ASSERT_TRUE(eventually([&] { return client.status(id).frames_done() == 1; }));
  const auto frameFile = farm.options.outputRoot / "requeue/shot.0001.exr";
  const std::string before = testing::fileBytes(frameFile);
  const ino_t firstAssembly = inodeOf(frameFile);

  // Tile 5 is row 1, column 1 of the 4 x 3 tiles.
  const v1::RequeueResponse requeued = client.requeue(id, 1, 5u, std::nullopt);
  EXPECT_EQ(requeued.tasks_requeued(), 1u);
  EXPECT_EQ(requeued.status().frames_done(), 0u);
  EXPECT_EQ(requeued.status().tiles_done(), 11u);
  auto again = leaseAndDeliver();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->frame(), 1);
  EXPECT_EQ(again->x0(), 32);
  EXPECT_EQ(again->y0(), 32);
  ASSERT_TRUE(eventually([&] { return client.status(id).frames_done() == 1; }));
  EXPECT_NE(inodeOf(frameFile), firstAssembly) << "frame 1 was not assembled again";
  EXPECT_EQ(testing::fileBytes(frameFile), before);

  // What is left is frame 2, and nothing of frame 1 again.
  for (int i = 0; i < 12; ++i) {
    auto task = leaseAndDeliver();
    ASSERT_TRUE(task);
    EXPECT_EQ(task->frame(), 2);
  }
  EXPECT_FALSE(leaseAndDeliver(200));
  ASSERT_EQ(farm.waitForJob(id).state(), v1::JOB_DONE);
  EXPECT_EQ(testing::fileBytes(frameFile), before);
  // The task history shows the tile's two deliveries.
  const v1::ListTasksResponse tasks = client.tasks(id, 1, false);
  ASSERT_EQ(tasks.tasks_size(), 13);
  for (const auto& task : tasks.tasks()) {
    if (task.kind() != "tile") continue;
    EXPECT_EQ(task.history_size(), task.tile() == 5 ? 2 : 1) << "tile " << task.tile();
    for (const auto& attempt : task.history()) {
      EXPECT_EQ(attempt.outcome(), "done");
      EXPECT_EQ(attempt.worker_id(), worker.workerId);
    }
  }
}

TEST(FarmJobControl, RequeueOfADoneJobRendersTheFrameAgainThroughTheCli) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(2, backend);
  const std::string id = client.submit(testing::smallJob("done/shot.####.exr", 2));
  ASSERT_EQ(farm.waitForJob(id).state(), v1::JOB_DONE);
  const auto frameFile = farm.options.outputRoot / "done/shot.0002.exr";
  const std::string before = testing::fileBytes(frameFile);
  const ino_t firstAssembly = inodeOf(frameFile);
  const int rendersBefore = backend->renders.load();
  // Frame 2's tile 0 is task 14 (frame 1: tasks 1-12 and its assembly 13).
  const auto requeued =
      tessera::testing::runTessera(fmt::format("requeue {} --task 14 {}", id, clientFlags(farm)));
  ASSERT_EQ(requeued.exitCode, 0) << requeued.output;
  EXPECT_NE(requeued.output.find("1 tile(s) requeued"), std::string::npos) << requeued.output;
  const v1::JobStatus status = farm.waitForJob(id);
  ASSERT_EQ(status.state(), v1::JOB_DONE) << status.error();
  EXPECT_EQ(status.frames_done(), 2u);
  EXPECT_NE(inodeOf(frameFile), firstAssembly);
  EXPECT_EQ(testing::fileBytes(frameFile), before);
  // A done job's spool is gone, so the frame's other tiles were rendered again too.
  EXPECT_GE(backend->renders.load() - rendersBefore, 12);
}

TEST(FarmJobControl, WorkersListShowsStateCurrentTaskTilesDoneAndHeartbeat) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(2, backend);
  const std::string done = client.submit(testing::smallJob("workers/a.####.exr", 2));
  ASSERT_EQ(farm.waitForJob(done).state(), v1::JOB_DONE);
  v1::ListWorkersResponse workers = client.workers();
  ASSERT_EQ(workers.workers_size(), 2);
  uint64_t tiles = 0;
  const int64_t now = farm.master->core().nowMs();
  for (const auto& worker : workers.workers()) {
    EXPECT_EQ(worker.state(), v1::WORKER_IDLE) << worker.worker_id();
    EXPECT_FALSE(worker.hostname().empty());
    EXPECT_EQ(worker.threads(), 1u);
    EXPECT_EQ(worker.current_tasks_size(), 0);
    EXPECT_LE(now - worker.last_heartbeat_unix_ms(), farm.options.scheduling.leaseDurationMs);
    EXPECT_GE(worker.last_heartbeat_unix_ms(), worker.registered_unix_ms());
    tiles += worker.tiles_done();
  }
  EXPECT_EQ(tiles, 24u);

  // Both busy on a tile that hangs until its lease is called off.
  backend->hangUntilCancelled = true;
  const std::string hanging = client.submit(testing::smallJob("workers/b.####.exr", 1));
  ASSERT_TRUE(eventually([&] {
    workers = client.workers();
    for (const auto& worker : workers.workers())
      if (worker.state() != v1::WORKER_BUSY) return false;
    return true;
  }));
  // One hanging tile each, perhaps with the next one leased ahead (prefetch).
  for (const auto& worker : workers.workers()) {
    ASSERT_GE(worker.current_tasks_size(), 1);
    ASSERT_LE(worker.current_tasks_size(), 2);
    for (const auto& task : worker.current_tasks()) {
      EXPECT_EQ(task.job_id(), hanging);
      EXPECT_EQ(task.frame(), 1);
      EXPECT_LT(task.tile(), 12u);
    }
  }
  const auto listed = tessera::testing::runTessera(fmt::format("workers {}", clientFlags(farm)));
  EXPECT_EQ(listed.exitCode, 0) << listed.output;
  EXPECT_NE(listed.output.find("BUSY"), std::string::npos) << listed.output;
  EXPECT_NE(listed.output.find(hanging + " frame 1 tile"), std::string::npos) << listed.output;
  client.cancel(hanging);
}

TEST(FarmJobControl, TaskHistoryShowsTheStoredErrorsAlsoAfterARestart) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  testing::WorkerCalls calls(farm.address());
  const testing::Caller worker = calls.registered(farm.options.workerToken);
  const std::string id = client.submit(testing::smallJob("history.exr"));
  v1::LeaseTaskResponse first;
  ASSERT_TRUE(calls.lease(worker, worker.workerId, &first).ok());
  ASSERT_TRUE(first.has_task());
  ASSERT_TRUE(calls.fail(worker, worker.workerId, first.task().lease_id()).ok());
  // Deliver tiles until the failed one came back (after its backoff) and was delivered too.
  bool retried = false;
  for (int i = 0; i < 12 && !retried; ++i) {
    v1::LeaseTaskResponse next;
    ASSERT_TRUE(calls.lease(worker, worker.workerId, &next).ok());
    ASSERT_TRUE(next.has_task());
    ASSERT_TRUE(
        calls.upload(worker, next.task().lease_id(), testing::patternTileExr(next.task())).ok());
    retried = next.task().task_id() == first.task().task_id();
  }
  ASSERT_TRUE(retried);

  v1::ListTasksResponse troubled = client.tasks(id, std::nullopt, true);
  ASSERT_EQ(troubled.tasks_size(), 1);
  const v1::TaskStatus& task = troubled.tasks(0);
  EXPECT_EQ(task.task_id(), first.task().task_id());
  EXPECT_EQ(task.state(), "done");
  EXPECT_EQ(task.attempts(), 1u);
  EXPECT_EQ(task.last_error(), "test failure");
  ASSERT_EQ(task.history_size(), 2);
  EXPECT_EQ(task.history(0).outcome(), "failed");
  EXPECT_EQ(task.history(0).error(), "test failure");
  EXPECT_EQ(task.history(1).outcome(), "done");
  EXPECT_EQ(client.tasks(id, std::nullopt, false).tasks_size(), 13);
  const auto shown = tessera::testing::runTessera(
      fmt::format("status {} --tasks --troubled {}", id, clientFlags(farm)));
  EXPECT_EQ(shown.exitCode, 0) << shown.output;
  EXPECT_NE(shown.output.find("1 failed attempt; last error: test failure"), std::string::npos)
      << shown.output;
  EXPECT_NE(shown.output.find(worker.workerId + " failed"), std::string::npos) << shown.output;

  // The attempt count and the error are stored; the history is this master's memory.
  farm.master.reset();
  farm.startMaster();
  troubled = client.tasks(id, std::nullopt, true);
  ASSERT_EQ(troubled.tasks_size(), 1);
  EXPECT_EQ(troubled.tasks(0).last_error(), "test failure");
  EXPECT_EQ(troubled.tasks(0).attempts(), 1u);
}

TEST(FarmJobControl, BadRequestsNameTheFieldAndTheCliExitsNonZero) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  const std::string id = client.submit(testing::smallJob("bad/shot.####.exr", 2));
  std::string message;
  EXPECT_EQ(codeOf([&] { client.pause("j-42"); }, &message), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(message.find("job_id: no job j-42"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { client.requeue(id, 3, std::nullopt, std::nullopt); }, &message),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("frame: job j-1 has no frame 3"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { client.requeue(id, 1, 12u, std::nullopt); }, &message),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("tile: frame 1 of job j-1 has tiles 0 to 11, not 12"), std::string::npos)
      << message;
  EXPECT_EQ(codeOf([&] { client.requeue(id, std::nullopt, std::nullopt, 999); }, &message),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("task_id:"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { client.requeue(id, std::nullopt, 2u, std::nullopt); }, &message),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("tile:"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { client.setPriority(id, 0); }, &message),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("priority: 0 is outside 1..100"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { client.tasks(id, 7, false); }, &message),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(message.find("frame: job j-1 has no frame 7"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { client.cancel(id); }), grpc::StatusCode::OK);
  EXPECT_EQ(codeOf([&] { client.requeue(id, 1, std::nullopt, std::nullopt); }, &message),
            grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(message.find("retry it"), std::string::npos) << message;

  const std::string flags = clientFlags(farm);
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"requeue " + id + " --frame 99", "frame: job j-1 has no frame 99"},
           {"requeue " + id + " --frame 1 --tile 40", "tile: frame 1 of job j-1"},
           {"requeue " + id, "give --frame N or --task ID"},
           {"pause j-42", "job_id: no job j-42"},
           {"resume j-42", "job_id: no job j-42"},
           {"priority " + id + " 500", "priority: 500 is outside 1..100"},
           {"status j-42 --tasks", "no job j-42"},
       }) {
    const auto result = tessera::testing::runTessera(args + " " + flags);
    EXPECT_NE(result.exitCode, 0) << args << ": " << result.output;
    EXPECT_NE(result.output.find(expected), std::string::npos) << args << ": " << result.output;
  }
}

TEST(FarmJobControl, JsonOutputIsTheApisMessages) {
  FarmHarness farm;
  farm.startMaster();
  auto client = farm.client();
  farm.startWorkers(1, std::make_shared<PatternBackend>());
  const std::string id = client.submit(testing::smallJob("json.exr"));
  const std::string flags = clientFlags(farm);
  const auto watched = tessera::testing::runTessera(fmt::format("watch {} --json {}", id, flags));
  ASSERT_EQ(watched.exitCode, 0) << watched.output;
  std::istringstream lines(watched.output);
  std::string line;
  v1::JobStatus last;
  int events = 0;
  while (std::getline(lines, line)) {
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(line, &last).ok()) << line;
    EXPECT_EQ(last.job_id(), id);
    ++events;
  }
  EXPECT_GE(events, 1);
  EXPECT_EQ(last.state(), v1::JOB_DONE);
  EXPECT_EQ(last.tiles_done(), 12u);

  const auto shown = tessera::testing::runTessera(fmt::format("status {} --json {}", id, flags));
  ASSERT_EQ(shown.exitCode, 0) << shown.output;
  v1::JobStatus status;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(shown.output, &status).ok())
      << shown.output;
  EXPECT_EQ(status.SerializeAsString(), client.status(id).SerializeAsString());

  const auto workers = tessera::testing::runTessera(fmt::format("workers --json {}", flags));
  ASSERT_EQ(workers.exitCode, 0) << workers.output;
  v1::ListWorkersResponse listed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(workers.output, &listed).ok())
      << workers.output;
  ASSERT_EQ(listed.workers_size(), 1);
  EXPECT_EQ(listed.workers(0).tiles_done(), 12u);

  const auto tasks =
      tessera::testing::runTessera(fmt::format("status {} --tasks --json {}", id, flags));
  ASSERT_EQ(tasks.exitCode, 0) << tasks.output;
  v1::ListTasksResponse listing;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(tasks.output, &listing).ok())
      << tasks.output;
  EXPECT_EQ(listing.tasks_size(), 13);
}

// ServerReflectionInfo is a bidirectional stream; without the reflection proto's generated code
// it is called through the generic stub with the request encoded by hand.
std::string listServicesByReflection(const std::string& address) {
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  grpc::CompletionQueue queue;
  void* tag = nullptr;
  bool ok = false;
  auto call = stub.PrepareCall(
      &context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &queue);
  call->StartCall(reinterpret_cast<void*>(1));
  queue.Next(&tag, &ok);
  std::string reply;
  if (ok) {
    // ServerReflectionRequest{list_services: ""}: field 7, length-delimited, empty.
    const std::string request("\x3a\x00", 2);
    grpc::Slice slice(request);
    grpc::ByteBuffer buffer(&slice, 1);
    call->Write(buffer, reinterpret_cast<void*>(2));
    queue.Next(&tag, &ok);
    call->WritesDone(reinterpret_cast<void*>(3));
    queue.Next(&tag, &ok);
    grpc::ByteBuffer answer;
    call->Read(&answer, reinterpret_cast<void*>(4));
    queue.Next(&tag, &ok);
    if (ok) {
      std::vector<grpc::Slice> slices;
      if (answer.Dump(&slices).ok())
        for (const auto& piece : slices)
          reply.append(reinterpret_cast<const char*>(piece.begin()), piece.size());
    }
  }
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  queue.Next(&tag, &ok);
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
  return reply;
}

TEST(FarmJobControl, TheMasterServesServerReflection) {
  FarmHarness farm;
  farm.startMaster();
  const std::string services = listServicesByReflection(farm.address());
  EXPECT_NE(services.find("tessera.v1.JobService"), std::string::npos) << services;
  EXPECT_NE(services.find("tessera.v1.TaskService"), std::string::npos) << services;
}

}  // namespace
}  // namespace tessera::node
