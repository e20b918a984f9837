#pragma once
// The system calls the tile spool makes on its files, behind an interface so that tests can fail
// them (a full disk, a failing fsync) without a real device.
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

}  // namespace tessera::scheduler
