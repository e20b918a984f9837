#pragma once
// What a master restarted after a crash right now would load: a copy of a store's files as they
// are on disk. An open SqliteJobStore holds its database's lock, so a test that looks while the
// store is still open reads a copy instead of opening the database a second time.
#include <filesystem>

#include "scheduler/sqlite_job_store.h"

namespace tessera::scheduler::testing {

inline StoredState loadCrashCopy(const std::filesystem::path& database) {
  const auto copy = database.parent_path() / "crash-copy";
  std::filesystem::remove_all(copy);
  std::filesystem::create_directories(copy);
  for (const char* suffix : {"", "-wal"}) {
    const std::filesystem::path file = database.string() + suffix;
    if (std::filesystem::exists(file))
      std::filesystem::copy_file(file, copy / (database.filename().string() + suffix));
  }
  StoredState state = SqliteJobStore(copy / database.filename()).load();
  std::filesystem::remove_all(copy);
  return state;
}

}  // namespace tessera::scheduler::testing
