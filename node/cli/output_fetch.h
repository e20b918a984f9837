#pragma once
// `tessera fetch JOB -o DIR`: the job's finished frames and previews copied from the master into
// DIR (under their output paths), streamed in chunks and verified by SHA-256. Resumable: a file
// already present with the right hash is skipped, and a partial download (NAME.part) continues
// where it stopped.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "node/cli/farm_client.h"

namespace tessera::node {

struct FetchReport {
  int fetched = 0;  // files written
  int skipped = 0;  // already present with the right hash
  uint64_t bytesReceived = 0;
  uint64_t chunks = 0;
};

// Why frames cannot be written beneath `directory` ("'a/b' is not a directory", naming the file
// in the way), or "" when it is a directory or can be made one. Checked before a job is watched
// to its end, so that a typo costs no render.
std::string fetchDirectoryProblem(const std::filesystem::path& directory);

// Throws FarmCallError from the master, std::runtime_error naming the file when a download
// does not match its hash twice or cannot be written.
FetchReport fetchJobOutputs(FarmClient& client, const std::string& jobId,
                            const std::filesystem::path& directory,
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace tessera::node
