// Worker identity: a lease only for a registered worker, acting only on one's own leases, blobs
// only for a job one holds a lease of, unguessable lease ids, sessions that survive a restart
// of the same master and no other; undecodable requests are INVALID_ARGUMENT.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <set>

#include "farm_fixture.h"
#include "node/common/content_hash.h"
#include "worker_calls.h"

namespace tessera::node {
namespace {

using testing::Caller;
using testing::FarmHarness;
using testing::WorkerCalls;

TEST(WorkerIdentity, ALeaseIsGrantedOnlyToARegisteredWorker) {
  FarmHarness farm;
  farm.startMaster();
  const std::string id = farm.client().submit(testing::smallJob("id.exr"));
  WorkerCalls calls(farm.address());
  const std::string token = farm.options.workerToken;
  for (const Caller& stranger : {Caller{token, "", ""}, Caller{token, "w-never", "00"},
                                 Caller{token, "w-never", std::string(64, 'a')}}) {
    v1::LeaseTaskResponse response;
    const grpc::Status status = calls.lease(stranger, "w-never", &response, 0);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED) << status.error_message();
    EXPECT_FALSE(status.error_message().empty());
    EXPECT_FALSE(response.has_task());
  }
  EXPECT_EQ(farm.client().status(id).tasks_running(), 0u);
  const Caller worker = calls.registered(token);
  v1::LeaseTaskResponse response;
  ASSERT_TRUE(calls.lease(worker, worker.workerId, &response).ok());
  EXPECT_TRUE(response.has_task());
  EXPECT_EQ(farm.client().status(id).tasks_running(), 1u);
}

TEST(WorkerIdentity, AWorkerCannotFailUploadOrExtendAnotherWorkersLease) {
  FarmHarness farm;
  farm.startMaster();
  const std::string id = farm.client().submit(testing::smallJob("id.exr"));
  WorkerCalls calls(farm.address());
  const Caller owner = calls.registered(farm.options.workerToken);
  const Caller thief = calls.registered(farm.options.workerToken);
  v1::LeaseTaskResponse leased;
  ASSERT_TRUE(calls.lease(owner, owner.workerId, &leased).ok());
  const v1::TaskAssignment& task = leased.task();
  const grpc::Status failed = calls.fail(thief, thief.workerId, task.lease_id());
  EXPECT_EQ(failed.error_code(), grpc::StatusCode::PERMISSION_DENIED) << failed.error_message();
  const grpc::Status stolen = calls.upload(thief, task.lease_id(), testing::patternTileExr(task));
  EXPECT_EQ(stolen.error_code(), grpc::StatusCode::PERMISSION_DENIED) << stolen.error_message();
  v1::HeartbeatResponse beat;
  ASSERT_TRUE(calls.heartbeat(thief, thief.workerId, task.lease_id(), &beat).ok());
  ASSERT_EQ(beat.stop_lease_ids_size(), 1);
  const v1::JobStatus status = farm.client().status(id);
  EXPECT_EQ(status.tiles_done(), 0u);
  EXPECT_EQ(status.tasks_running(), 1u);
  // The owner's lease was neither consumed nor failed: the owner delivers it.
  const grpc::Status delivered =
      calls.upload(owner, task.lease_id(), testing::patternTileExr(task));
  EXPECT_TRUE(delivered.ok()) << delivered.error_message();
  EXPECT_EQ(farm.client().status(id).tiles_done(), 1u);
}

TEST(WorkerIdentity, GetAssetServesOnlyBlobsOfAJobTheCallerHoldsALeaseOf) {
  FarmHarness farm;
  std::ofstream(farm.options.assetRoot / "box.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(farm.options.assetRoot / "other.obj") << "v 0 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n";
  farm.startMaster();
  auto meshJob = [](const std::string& output, const std::string& mesh) {
    v1::JobSpec spec = testing::smallJob(output);
    auto* object = spec.mutable_scene()->add_objects();
    object->set_name("mesh");
    object->mutable_mesh()->set_path(mesh);
    return spec;
  };
  farm.client().submit(meshJob("a.exr", "box.obj"));
  farm.client().submit(meshJob("b.exr", "other.obj"));
  WorkerCalls calls(farm.address());
  const Caller worker = calls.registered(farm.options.workerToken);
  const std::string boxHash = contentHash(testing::fileBytes(farm.options.assetRoot / "box.obj"));
  const std::string otherHash =
      contentHash(testing::fileBytes(farm.options.assetRoot / "other.obj"));
  // Registered, but no lease yet: nothing.
  EXPECT_EQ(calls.getAsset(worker, worker.workerId, boxHash).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  v1::LeaseTaskResponse leased;
  ASSERT_TRUE(calls.lease(worker, worker.workerId, &leased).ok());
  ASSERT_EQ(leased.task().assets_size(), 1);
  const std::string leasedHash = leased.task().assets(0).content_hash();
  ASSERT_TRUE(leasedHash == boxHash || leasedHash == otherHash);
  const std::string otherJobsHash = leasedHash == boxHash ? otherHash : boxHash;
  std::string bytes;
  EXPECT_TRUE(calls.getAsset(worker, worker.workerId, leasedHash, &bytes).ok());
  EXPECT_EQ(contentHash(bytes), leasedHash);
  EXPECT_TRUE(calls.getAsset(worker, worker.workerId, leased.task().scene_hash()).ok());
  // A blob of the job it holds no lease of, and a hash nothing needs.
  EXPECT_EQ(calls.getAsset(worker, worker.workerId, otherJobsHash).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(calls.getAsset(worker, worker.workerId, std::string(64, '0')).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  // Another registered worker, with no lease, gets nothing of the leased job either.
  const Caller idle = calls.registered(farm.options.workerToken);
  EXPECT_EQ(calls.getAsset(idle, idle.workerId, leasedHash).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  // Once the lease ends, the blob is no longer served.
  ASSERT_TRUE(calls.fail(worker, worker.workerId, leased.task().lease_id()).ok());
  EXPECT_EQ(calls.getAsset(worker, worker.workerId, leasedHash).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
}

TEST(WorkerIdentity, LeaseIdsCarry128RandomBits) {
  FarmHarness farm;
  farm.startMaster();
  farm.client().submit(testing::smallJob("id.exr"));
  WorkerCalls calls(farm.address());
  const Caller worker = calls.registered(farm.options.workerToken);
  std::set<std::string> randomParts;
  for (int i = 0; i < 6; ++i) {  // smallJob has 4 x 3 tiles
    v1::LeaseTaskResponse leased;
    ASSERT_TRUE(calls.lease(worker, worker.workerId, &leased).ok());
    ASSERT_TRUE(leased.has_task());
    const std::string& id = leased.task().lease_id();
    const std::string random = id.substr(id.rfind('-') + 1);
    EXPECT_EQ(random.size(), 32u) << id;
    EXPECT_EQ(random.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
    randomParts.insert(random);
  }
  EXPECT_EQ(randomParts.size(), 6u);
  const Caller second = calls.registered(farm.options.workerToken);
  EXPECT_NE(second.workerId, worker.workerId);
  EXPECT_NE(second.sessionKey, worker.sessionKey);
  EXPECT_EQ(second.sessionKey.size(), 64u);
}

TEST(WorkerIdentity, ASessionSurvivesAMasterRestartButNotAnotherMaster) {
  FarmHarness farm;
  farm.startMaster();
  const std::string id = farm.client().submit(testing::smallJob("id.exr"));
  WorkerCalls calls(farm.address());
  const Caller worker = calls.registered(farm.options.workerToken);
  struct stat info {};
  ASSERT_EQ(::stat((farm.options.dataDirectory / "worker-session.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  farm.master.reset();
  farm.startMaster();
  v1::LeaseTaskResponse leased;
  const grpc::Status status = calls.lease(worker, worker.workerId, &leased);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(leased.has_task());
  EXPECT_EQ(farm.client().status(id).tasks_running(), 1u);

  FarmHarness elsewhere("elsewhere");
  elsewhere.startMaster();
  elsewhere.client().submit(testing::smallJob("id.exr"));
  WorkerCalls foreign(elsewhere.address());
  EXPECT_EQ(foreign.lease(worker, worker.workerId, &leased, 0).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
}

TEST(WorkerIdentity, ASecretFileOthersCanReadIsRefused) {
  FarmHarness farm;
  std::filesystem::create_directories(farm.options.dataDirectory);
  const auto secret = farm.options.dataDirectory / "worker-session.key";
  std::ofstream(secret) << std::string(32, 'k');
  std::filesystem::permissions(secret, std::filesystem::perms::owner_read |
                                           std::filesystem::perms::owner_write |
                                           std::filesystem::perms::others_read);
  try {
    farm.startMaster();
    FAIL() << "started with a world-readable session secret";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("worker-session.key"), std::string::npos)
        << error.what();
  }
}

// One raw request, as bytes, through a generic stub.
grpc::Status rawCall(const std::string& address, const std::string& method,
                     const std::string& token, const std::string& bytes) {
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  addCallToken(context, token);
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  return genericUnaryCall(stub, context, method, bytes).status;
}

TEST(WorkerIdentity, UndecodableRequestsAreInvalidArgumentWithAMessage) {
  FarmHarness farm;
  farm.startMaster();
  const std::string notProtobuf = "\xff\xff\xff\xff";
  const std::string notUtf8("\x0a\x02\xff\xfe", 4);  // field 1 (a string) with invalid UTF-8
  for (const auto& [method, token] : std::vector<std::pair<std::string, std::string>>{
           {"/tessera.v1.JobService/SubmitJob", farm.options.clientToken},
           {"/tessera.v1.JobService/GetJob", farm.options.clientToken},
           {"/tessera.v1.TaskService/RegisterWorker", farm.options.workerToken}}) {
    for (const std::string& bytes : {notProtobuf, notUtf8}) {
      const grpc::Status status = rawCall(farm.address(), method, token, bytes);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
          << method << ": " << status.error_message();
      EXPECT_NE(status.error_message().find(method), std::string::npos) << status.error_message();
    }
  }
  EXPECT_TRUE(farm.client().list(true).empty());
}

}  // namespace
}  // namespace tessera::node
