#include "scheduler/radiosity_round_store.h"

#include <sqlite3.h>

#include <stdexcept>

namespace tessera::scheduler {
namespace {

struct Statement {
  Statement(sqlite3* db, const char* sql) : db(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &statement, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("radiosity store: ") + sqlite3_errmsg(db) +
                               " in: " + sql);
  }
  ~Statement() { sqlite3_finalize(statement); }
  void text(int index, const std::string& value) {
    sqlite3_bind_text(statement, index, value.data(), static_cast<int>(value.size()),
                      SQLITE_TRANSIENT);
  }
  std::string column(int index) {
    const auto* text = sqlite3_column_text(statement, index);
    return text ? reinterpret_cast<const char*>(text) : "";
  }
  // SQLITE_ROW or SQLITE_DONE; anything else throws.
  int step(const char* what) {
    const int result = sqlite3_step(statement);
    if (result != SQLITE_ROW && result != SQLITE_DONE)
      throw std::runtime_error(std::string("radiosity store: cannot ") + what + ": " +
                               sqlite3_errmsg(db));
    return result;
  }
  sqlite3* db;
  sqlite3_stmt* statement = nullptr;
};

}  // namespace

RadiosityRoundStore::RadiosityRoundStore(const std::filesystem::path& database) {
  if (sqlite3_open(database.c_str(), &db_) != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open radiosity store " + database.string() + ": " + message);
  }
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec(
      "CREATE TABLE IF NOT EXISTS radiosity_rounds (job_id TEXT, solve INTEGER, round INTEGER,"
      " progress_hash TEXT, input_hash TEXT, PRIMARY KEY (job_id, solve, round))");
  exec(
      "CREATE TABLE IF NOT EXISTS radiosity_solutions (job_id TEXT, solve INTEGER,"
      " solution_hash TEXT, PRIMARY KEY (job_id, solve))");
  exec(
      "CREATE TABLE IF NOT EXISTS radiosity_preparations (farm_key TEXT PRIMARY KEY,"
      " prepared_hash TEXT)");
}

RadiosityRoundStore::~RadiosityRoundStore() {
  sqlite3_close(db_);
}

void RadiosityRoundStore::exec(const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw std::runtime_error(std::string("radiosity store: ") + message + " in: " + sql);
  }
}

void RadiosityRoundStore::putRound(const std::string& jobId, int solve,
                                   const RadiosityRoundRow& row) {
  Statement s(db_, "INSERT OR REPLACE INTO radiosity_rounds VALUES (?,?,?,?,?)");
  s.text(1, jobId);
  sqlite3_bind_int(s.statement, 2, solve);
  sqlite3_bind_int64(s.statement, 3, row.round);
  s.text(4, row.progressHash);
  s.text(5, row.inputHash);
  s.step("store a radiosity round");
}

std::optional<RadiosityRoundRow> RadiosityRoundStore::lastRound(const std::string& jobId,
                                                                int solve) {
  Statement s(db_,
              "SELECT round, progress_hash, input_hash FROM radiosity_rounds WHERE job_id=? AND "
              "solve=? ORDER BY round DESC LIMIT 1");
  s.text(1, jobId);
  sqlite3_bind_int(s.statement, 2, solve);
  if (s.step("read radiosity rounds") != SQLITE_ROW) return std::nullopt;
  RadiosityRoundRow row;
  row.round = sqlite3_column_int64(s.statement, 0);
  row.progressHash = s.column(1);
  row.inputHash = s.column(2);
  return row;
}

void RadiosityRoundStore::putSolution(const std::string& jobId, int solve,
                                      const std::string& solutionHash) {
  Statement s(db_, "INSERT OR REPLACE INTO radiosity_solutions VALUES (?,?,?)");
  s.text(1, jobId);
  sqlite3_bind_int(s.statement, 2, solve);
  s.text(3, solutionHash);
  s.step("store a radiosity solution");
}

std::optional<std::string> RadiosityRoundStore::solution(const std::string& jobId, int solve) {
  Statement s(db_, "SELECT solution_hash FROM radiosity_solutions WHERE job_id=? AND solve=?");
  s.text(1, jobId);
  sqlite3_bind_int(s.statement, 2, solve);
  if (s.step("read radiosity solutions") != SQLITE_ROW) return std::nullopt;
  return s.column(0);
}

void RadiosityRoundStore::putPreparation(const std::string& farmKey,
                                         const std::string& preparedHash) {
  Statement s(db_, "INSERT OR REPLACE INTO radiosity_preparations VALUES (?,?)");
  s.text(1, farmKey);
  s.text(2, preparedHash);
  s.step("store a radiosity preparation");
}

std::optional<std::string> RadiosityRoundStore::preparation(const std::string& farmKey) {
  Statement s(db_, "SELECT prepared_hash FROM radiosity_preparations WHERE farm_key=?");
  s.text(1, farmKey);
  if (s.step("read radiosity preparations") != SQLITE_ROW) return std::nullopt;
  return s.column(0);
}

void RadiosityRoundStore::forget(const std::string& jobId) {
  for (const char* sql : {"DELETE FROM radiosity_rounds WHERE job_id=?",
                          "DELETE FROM radiosity_solutions WHERE job_id=?"}) {
    Statement s(db_, sql);
    s.text(1, jobId);
    s.step("forget a job's radiosity rounds");
  }
}

}  // namespace tessera::scheduler
