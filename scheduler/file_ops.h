#pragma once
// The system calls the tile spool makes on its files, behind an interface so that tests can fail
// them (a full disk, a failing fsync) without a real device, and a throwaway spool can skip
// its fsyncs.
#include <unistd.h>

#include <cstddef>

namespace tessera::scheduler {

class FileOps {
 public:
  virtual ~FileOps() = default;
  virtual ssize_t write(int fd, const void* data, size_t size) const {
    return ::write(fd, data, size);
  }
  virtual int fsync(int fd) const { return ::fsync(fd); }
  virtual int close(int fd) const { return ::close(fd); }
};

// For a spool that dies with the process (the local farm's scratch directory): nothing in it
// has to survive a crash, so nothing is forced to the disk.
class UnsyncedFileOps final : public FileOps {
 public:
  int fsync(int) const override { return 0; }
};

}  // namespace tessera::scheduler
