// TLS from certificate and key files: a job runs over TLS; a plaintext client is refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "farm_fixture.h"

namespace tessera::node {
namespace {

// A self-signed certificate for 127.0.0.1 and localhost, made with the openssl command.
bool makeSelfSignedCertificate(const std::filesystem::path& directory) {
  const std::string command =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost"
      " -addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout '" +
      (directory / "key.pem").string() + "' -out '" + (directory / "cert.pem").string() +
      "' >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

TEST(FarmTls, JobRunsOverTlsAndPlaintextClientsAreRefused) {
  testing::FarmHarness farm("tls");
  ASSERT_TRUE(makeSelfSignedCertificate(farm.root)) << "the openssl command failed";
  farm.options.tls = TlsFiles{farm.root / "cert.pem", farm.root / "key.pem"};
  farm.startMaster();
  auto backend = std::make_shared<testing::PatternBackend>();
  WorkerOptions worker;
  worker.masterAddress = farm.address();
  worker.token = farm.options.workerToken;
  worker.rootCertificate = farm.root / "cert.pem";
  worker.cacheDirectory = farm.root / "cache";
  worker.backend = backend;
  worker.leaseWaitMs = 200;
  FarmWorker tlsWorker(worker);
  std::atomic<bool> stop{false};
  std::thread thread([&] { tlsWorker.run(stop); });

  FarmClient client(farm.address(), farm.options.clientToken, farm.root / "cert.pem");
  const std::string id = client.submit(testing::smallJob("tls.exr"));
  const v1::JobStatus done = client.watch(id, 20, nullptr);
  EXPECT_EQ(done.state(), v1::JOB_DONE) << done.error();
  EXPECT_EQ(backend->renders.load(), 12);
  stop = true;
  thread.join();

  FarmClient plaintext(farm.address(), farm.options.clientToken);
  try {
    plaintext.list(true);
    FAIL() << "a plaintext client reached the TLS master";
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::UNAVAILABLE) << error.what();
  }
}

TEST(FarmTls, MissingOrMalformedFilesAreClearErrors) {
  testing::FarmHarness farm("tls-bad");
  std::ofstream(farm.root / "key.pem") << "not a key";
  farm.options.tls = TlsFiles{farm.root / "cert.pem", farm.root / "missing-key.pem"};
  try {
    farm.startMaster();
    FAIL() << "started without a key";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing-key.pem"), std::string::npos) << error.what();
  }
  farm.options.tls = TlsFiles{farm.root / "cert.pem", farm.root / "key.pem"};
  try {
    farm.startMaster();
    FAIL() << "started with a malformed key";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("key.pem is not a PEM file"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace tessera::node
