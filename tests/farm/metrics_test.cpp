// The master's Prometheus /metrics on loopback: a job run to DONE is scraped with a plain HTTP
// client, the text exposition format is parsed and its values checked against the job.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <map>
#include <sstream>
#include <string>

#include "farm_fixture.h"

namespace tessera::node {
namespace {

struct HttpReply {
  int status = 0;
  std::string body;
};

// GET `path` from 127.0.0.1:`port` over a raw socket (HTTP/1.0, so the reply ends at close).
HttpReply httpGet(int port, const std::string& path, const std::string& authorization) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  HttpReply reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return reply;
  }
  std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n";
  if (!authorization.empty()) request += "Authorization: " + authorization + "\r\n";
  request += "\r\n";
  EXPECT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  std::string raw;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) raw.append(buffer, n);
  ::close(fd);
  std::istringstream statusLine(raw.substr(0, raw.find("\r\n")));
  std::string version;
  statusLine >> version >> reply.status;
  const size_t bodyStart = raw.find("\r\n\r\n");
  if (bodyStart != std::string::npos) reply.body = raw.substr(bodyStart + 4);
  return reply;
}

// Samples of the text exposition format by their full name with labels, e.g.
// `tessera_jobs{state="done"}`; comment lines (# HELP, # TYPE) are checked to be well formed.
std::map<std::string, double> parseExposition(const std::string& text) {
  std::map<std::string, double> samples;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      EXPECT_TRUE(line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) << line;
      continue;
    }
    // The value follows the last space outside the label braces (an optional timestamp is
    // not used by this exporter).
    const size_t closing = line.find('}');
    const size_t space = line.find(' ', closing == std::string::npos ? 0 : closing);
    EXPECT_NE(space, std::string::npos) << line;
    if (space == std::string::npos) continue;
    samples[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return samples;
}

TEST(Metrics, ScrapeAfterAJobCountsItsTilesAndNeedsTheToken) {
  testing::FarmHarness farm("metrics");
  farm.options.metricsListen = "127.0.0.1:0";
  farm.startMaster();
  const int port = farm.master->metricsPort();
  ASSERT_GT(port, 0);
  farm.startWorkers(1, std::make_shared<testing::PatternBackend>());
  auto client = farm.client();
  const std::string id = client.submit(testing::smallJob("metrics/shot.####.exr", 2));
  const v1::JobStatus status = farm.waitForJob(id);
  ASSERT_EQ(status.state(), v1::JOB_DONE);
  ASSERT_GT(status.tiles_total(), 0u);

  EXPECT_EQ(httpGet(port, "/metrics", "").status, 401);
  EXPECT_EQ(httpGet(port, "/metrics", "Bearer wrong-token").status, 401);
  EXPECT_EQ(httpGet(port, "/metrics", "Bearer " + farm.options.workerToken).status, 401);
  const HttpReply reply = httpGet(port, "/metrics", "Bearer " + farm.options.clientToken);
  ASSERT_EQ(reply.status, 200);
  const auto samples = parseExposition(reply.body);

  EXPECT_EQ(samples.at("tessera_tiles_accepted"), static_cast<double>(status.tiles_total()));
  EXPECT_EQ(samples.at("tessera_jobs{state=\"done\"}"), 1);
  EXPECT_EQ(samples.at("tessera_jobs{state=\"running\"}"), 0);
  EXPECT_EQ(samples.at("tessera_jobs{state=\"failed\"}"), 0);
  EXPECT_EQ(samples.at("tessera_tile_tasks{state=\"done\"}"),
            static_cast<double>(status.tiles_total()));
  EXPECT_EQ(samples.at("tessera_tile_tasks{state=\"queued\"}"), 0);
  EXPECT_EQ(samples.at("tessera_tile_tasks{state=\"leased\"}"), 0);
  EXPECT_EQ(
      samples.at("tessera_workers{state=\"idle\"}") + samples.at("tessera_workers{state=\"busy\"}"),
      1);
  // Two frames assembled, each observed once.
  EXPECT_EQ(samples.at("tessera_frame_assembly_seconds_count"), 2);
}

TEST(Metrics, NoAuthServesWithoutAToken) {
  testing::FarmHarness farm("metrics-open");
  farm.options.metricsListen = "127.0.0.1:0";
  farm.options.metricsNoAuth = true;
  farm.startMaster();
  const HttpReply reply = httpGet(farm.master->metricsPort(), "/metrics", "");
  ASSERT_EQ(reply.status, 200);
  const auto samples = parseExposition(reply.body);
  EXPECT_EQ(samples.at("tessera_tiles_accepted"), 0);
  EXPECT_EQ(samples.at("tessera_jobs{state=\"queued\"}"), 0);
}

TEST(Metrics, OffByDefault) {
  testing::FarmHarness farm("metrics-off");
  farm.startMaster();
  EXPECT_EQ(farm.master->metricsPort(), 0);
}

}  // namespace
}  // namespace tessera::node
