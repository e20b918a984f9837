#pragma once
// Accepted tiles wait in a spool directory as the EXR bytes the worker sent, one file per tile
// task, until their frame is assembled. The spool is what makes a restart cheap: a tile whose
// task is marked done in the store has its file here, so it is never rendered again.
//
// A spooled file is the EXR followed by a trailer (its size and SHA-256), so a file that a
// crash, a full disk or an operator truncated is recognised when it is read, not trusted.
// Writing is two steps: stage() writes a temporary file and checks every write, the fsync and
// the close, then reads it back and compares size and digest; publish() renames it into place.
// The scheduler runs publish() only while the lease is still valid, so a refused upload leaves
// no file behind.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scheduler/file_ops.h"
#include "scheduler/task.h"

namespace tessera::scheduler {

// The spool could not store a tile durably (no space, an I/O error). Nothing was published.
struct SpoolWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A spooled tile is missing or damaged: its task must be rendered again.
struct SpoolTileUnusable : std::runtime_error {
  SpoolTileUnusable(TaskId taskId, const std::string& message)
      : std::runtime_error(message), taskId(taskId) {}
  TaskId taskId;
};

class TileSpool {
 public:
  explicit TileSpool(std::filesystem::path directory,
                     std::shared_ptr<const FileOps> ops = std::make_shared<FileOps>());

  // A verified temporary file; removed on destruction unless published.
  class Staged {
   public:
    Staged(std::filesystem::path temporary, std::filesystem::path target,
           std::shared_ptr<const FileOps> ops)
        : temporary_(std::move(temporary)), target_(std::move(target)), ops_(std::move(ops)) {}
    ~Staged();
    Staged(Staged&& other) noexcept;
    Staged(const Staged&) = delete;
    Staged& operator=(const Staged&) = delete;
    Staged& operator=(Staged&&) = delete;
    // Renames the file into place (throws SpoolWriteError).
    void publish();

   private:
    std::filesystem::path temporary_, target_;
    std::shared_ptr<const FileOps> ops_;
    bool done_ = false;
  };

  // Throws SpoolWriteError naming the file and the failed call.
  Staged stage(const std::string& jobId, TaskId taskId, std::string_view bytes) const;
  // stage() and publish() at once, for callers that hold no lease.
  void write(const std::string& jobId, TaskId taskId, std::string_view bytes) const;
  // The EXR bytes. Throws SpoolTileUnusable when the file is missing, short or damaged.
  std::string read(const std::string& jobId, TaskId taskId) const;
  void removeJob(const std::string& jobId) const;
  // Removes temporary files left by a process that died while staging; returns how many.
  int removeTemporaries() const;
  // Job directories present in the spool.
  std::vector<std::string> jobs() const;
  std::filesystem::path path(const std::string& jobId, TaskId taskId) const;

 private:
  std::filesystem::path directory_;
  std::shared_ptr<const FileOps> ops_;
};

}  // namespace tessera::scheduler
