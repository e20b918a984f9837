// Frames out over real gRPC on 127.0.0.1: `tessera fetch` copies a job's frames and previews
// byte for byte in chunks, skips files already present with the right hash, re-fetches a damaged
// one, resumes a partial download, refuses paths that are not the job's finished files, and
// `submit --watch --fetch DIR` does the round trip from a scene file.
#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "farm_fixture.h"
#include "node/cli/output_fetch.h"
#include "tests/support/run_command.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;
using testing::PatternBackend;

ino_t inodeOf(const std::filesystem::path& file) {
  struct stat info {};
  return ::stat(file.c_str(), &info) == 0 ? info.st_ino : 0;
}

// The files under `directory`, relative, sorted.
std::vector<std::string> filesUnder(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(directory))
    if (entry.is_regular_file())
      names.push_back(std::filesystem::relative(entry.path(), directory).string());
  std::sort(names.begin(), names.end());
  return names;
}

class FarmFetch : public ::testing::Test {
 protected:
  void SetUp() override {
    farm.options.limits.maxChunkBytes = 4096;  // several chunks a file
    farm.startMaster();
    farm.startWorkers(2, std::make_shared<PatternBackend>());
    v1::JobSpec spec = testing::smallJob("seq/shot.####.exr", 3);
    spec.set_write_preview(true);
    jobId = farm.client().submit(spec);
    ASSERT_EQ(farm.waitForJob(jobId).state(), v1::JOB_DONE);
  }

  const std::vector<std::string> expected{"seq/shot.0001.exr", "seq/shot.0001.png",
                                          "seq/shot.0002.exr", "seq/shot.0002.png",
                                          "seq/shot.0003.exr", "seq/shot.0003.png"};
  FarmHarness farm;
  std::string jobId;
};

TEST_F(FarmFetch, FetchCopiesEveryFrameAndPreviewByteForByteInChunks) {
  auto client = farm.client();
  const auto listed = client.listOutputs(jobId);
  ASSERT_EQ(listed.size(), 6u);
  const auto into = farm.root / "fetched";
  const FetchReport report = fetchJobOutputs(client, jobId, into);
  EXPECT_EQ(report.fetched, 6);
  EXPECT_EQ(report.skipped, 0);
  ASSERT_EQ(filesUnder(into), expected);
  uint64_t total = 0;
  for (const auto& name : expected) {
    const std::string bytes = testing::fileBytes(farm.options.outputRoot / name);
    ASSERT_FALSE(bytes.empty()) << name;
    EXPECT_EQ(testing::fileBytes(into / name), bytes) << name;
    total += bytes.size();
  }
  EXPECT_EQ(report.bytesReceived, total);
  EXPECT_GT(report.chunks, 6u) << "a 4 KiB chunk limit splits the frames";
  EXPECT_GE(report.chunks, total / 4096);
}

TEST_F(FarmFetch, FetchAgainSkipsWhatIsThereAndRepairsADamagedFile) {
  auto client = farm.client();
  const auto into = farm.root / "fetched";
  fetchJobOutputs(client, jobId, into);
  const ino_t untouched = inodeOf(into / "seq/shot.0001.exr");
  FetchReport again = fetchJobOutputs(client, jobId, into);
  EXPECT_EQ(again.fetched, 0);
  EXPECT_EQ(again.skipped, 6);
  EXPECT_EQ(again.bytesReceived, 0u);
  EXPECT_EQ(inodeOf(into / "seq/shot.0001.exr"), untouched);
  // One byte flipped, same size: only the hash tells.
  {
    std::fstream file(into / "seq/shot.0002.exr", std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(100);
    file.put('\x5a' ^ testing::fileBytes(into / "seq/shot.0002.exr")[100]);
  }
  again = fetchJobOutputs(client, jobId, into);
  EXPECT_EQ(again.fetched, 1);
  EXPECT_EQ(again.skipped, 5);
  EXPECT_EQ(testing::fileBytes(into / "seq/shot.0002.exr"),
            testing::fileBytes(farm.options.outputRoot / "seq/shot.0002.exr"));
}

TEST_F(FarmFetch, APartialDownloadResumesWhereItStopped) {
  auto client = farm.client();
  const auto into = farm.root / "fetched";
  const std::string frame = testing::fileBytes(farm.options.outputRoot / "seq/shot.0003.exr");
  ASSERT_GT(frame.size(), 1000u);
  std::filesystem::create_directories(into / "seq");
  {
    std::ofstream part(into / "seq/shot.0003.exr.part", std::ios::binary);
    part.write(frame.data(), 1000);
  }
  const FetchReport report = fetchJobOutputs(client, jobId, into);
  EXPECT_EQ(report.fetched, 6);
  uint64_t others = 0;
  for (const auto& name : expected)
    if (name != "seq/shot.0003.exr")
      others += testing::fileBytes(farm.options.outputRoot / name).size();
  EXPECT_EQ(report.bytesReceived, others + frame.size() - 1000) << "the first 1000 bytes were kept";
  EXPECT_EQ(testing::fileBytes(into / "seq/shot.0003.exr"), frame);
  EXPECT_FALSE(std::filesystem::exists(into / "seq/shot.0003.exr.part"));
  // A partial file that does not match is fetched again whole.
  {
    std::ofstream part(into / "seq/shot.0001.exr.part", std::ios::binary);
    part << "not the start of that frame";
  }
  std::filesystem::remove(into / "seq/shot.0001.exr");
  const FetchReport repaired = fetchJobOutputs(client, jobId, into);
  EXPECT_EQ(repaired.fetched, 1);
  EXPECT_EQ(testing::fileBytes(into / "seq/shot.0001.exr"),
            testing::fileBytes(farm.options.outputRoot / "seq/shot.0001.exr"));
}

TEST_F(FarmFetch, OnlyTheJobsFinishedFilesCanBeFetched) {
  auto client = farm.client();
  const std::string other = client.submit(testing::smallJob("elsewhere.exr"));
  ASSERT_EQ(farm.waitForJob(other).state(), v1::JOB_DONE);
  for (const std::string& path : {std::string("elsewhere.exr"), std::string("../data/jobs.db"),
                                  std::string("seq/shot.0004.exr"), std::string("/etc/passwd")}) {
    try {
      client.fetchOutput(jobId, path, 0, [](const std::string&) {});
      ADD_FAILURE() << path << " was served";
    } catch (const FarmCallError& error) {
      EXPECT_EQ(error.code, grpc::StatusCode::INVALID_ARGUMENT) << path << ": " << error.what();
      EXPECT_NE(std::string(error.what()).find("path:"), std::string::npos) << error.what();
    }
  }
  try {
    client.listOutputs("j-99");
    ADD_FAILURE() << "listed an unknown job";
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::NOT_FOUND);
    EXPECT_NE(std::string(error.what()).find("job_id: no job j-99"), std::string::npos);
  }
  const auto result = tessera::testing::runTessera(
      fmt::format("fetch j-99 -o {} --master {} --token {}", (farm.root / "x").string(),
                  farm.address(), farm.options.clientToken));
  EXPECT_NE(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("job_id: no job j-99"), std::string::npos) << result.output;
}

TEST_F(FarmFetch, SubmitWatchFetchDoesTheRoundTripFromAnyDirectory) {
  const auto sceneFile = farm.root / "ball.txtpb";
  {
    std::string text;
    ASSERT_TRUE(google::protobuf::TextFormat::PrintToString(testing::smallScene(), &text));
    std::ofstream(sceneFile) << text;
  }
  const auto into = farm.root / "round-trip";
  const auto result = tessera::testing::runTessera(fmt::format(
      "submit {} -o trip/shot.####.exr --frames 1-2 --watch --fetch {} --master {} --token {}",
      sceneFile.string(), into.string(), farm.address(), farm.options.clientToken));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("4 fetched"), std::string::npos) << result.output;
  ASSERT_EQ(filesUnder(into),
            (std::vector<std::string>{"trip/shot.0001.exr", "trip/shot.0001.png",
                                      "trip/shot.0002.exr", "trip/shot.0002.png"}));
  for (const auto& name : filesUnder(into))
    EXPECT_EQ(testing::fileBytes(into / name), testing::fileBytes(farm.options.outputRoot / name))
        << name;
  const auto again = tessera::testing::runTessera(
      fmt::format("fetch j-{} -o {} --master {} --token {}", 2, into.string(), farm.address(),
                  farm.options.clientToken));
  EXPECT_EQ(again.exitCode, 0) << again.output;
  EXPECT_NE(again.output.find("0 fetched, 4 already present"), std::string::npos) << again.output;
}

}  // namespace
}  // namespace tessera::node
