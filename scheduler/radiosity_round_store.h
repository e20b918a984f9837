#pragma once
// Where a master keeps its radiosity solves durable, in the job database (its own tables, its
// own connection): per farm solve key, the content hash of the solve's preparation; per solve
// and round, the content hash of the progress before the round and of
// the round's input; per finished solve, the hash of its solution. The blobs themselves are
// files named by hash. Rows are written before the tasks they describe, and rewriting a row
// with the same values is harmless, so a restart at any point re-derives the same rounds.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace tessera::scheduler {

struct RadiosityRoundRow {
  int64_t round = 0;
  std::string progressHash;  // ProgressiveProgress before the round
  std::string inputHash;     // RoundInput of the round (empty: the solve stopped before it)
};

class RadiosityRoundStore {
 public:
  explicit RadiosityRoundStore(const std::filesystem::path& database);
  ~RadiosityRoundStore();
  RadiosityRoundStore(const RadiosityRoundStore&) = delete;
  RadiosityRoundStore& operator=(const RadiosityRoundStore&) = delete;

  void putRound(const std::string& jobId, int solve, const RadiosityRoundRow& row);
  std::optional<RadiosityRoundRow> lastRound(const std::string& jobId, int solve);
  void putSolution(const std::string& jobId, int solve, const std::string& solutionHash);
  std::optional<std::string> solution(const std::string& jobId, int solve);
  // A solve's preparation (radiosity::PreparedSolve blob) by farm solve key: shared by every
  // job whose frames have that key, and kept when a job is forgotten.
  void putPreparation(const std::string& farmKey, const std::string& preparedHash);
  std::optional<std::string> preparation(const std::string& farmKey);
  // Deletes every row of the job.
  void forget(const std::string& jobId);

 private:
  void exec(const char* sql);
  sqlite3* db_ = nullptr;
};

}  // namespace tessera::scheduler
