#pragma once
// Accepted tiles wait in a spool directory as the EXR bytes the worker sent, one file per tile
// task, until their frame is assembled. The spool is what makes a restart cheap: a tile whose
// task is marked done in the store has its file here, so it is never rendered again.
#include <filesystem>
#include <string>
#include <string_view>

#include "scheduler/task.h"

namespace tessera::scheduler {

class TileSpool {
 public:
  explicit TileSpool(std::filesystem::path directory);

  // Writes atomically (temporary name, fsync, rename): a crash leaves the old file or none.
  void write(const std::string& jobId, TaskId taskId, std::string_view bytes) const;
  // Throws std::runtime_error naming the file when it is missing or unreadable.
  std::string read(const std::string& jobId, TaskId taskId) const;
  void removeJob(const std::string& jobId) const;
  std::filesystem::path path(const std::string& jobId, TaskId taskId) const;

 private:
  std::filesystem::path directory_;
};

}  // namespace tessera::scheduler
