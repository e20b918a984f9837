#pragma once
// A file is written under a temporary name in its destination's directory and renamed into
// place only when complete, so the destination never holds a half-written file. rename(2) within
// one directory is atomic; the data is fsync'ed first so a crash cannot leave an empty file.
#include <filesystem>

namespace tessera {

// Throws ImageIoError naming `finalPath` when its directory does not exist or is not one.
void validateOutputDirectory(const std::filesystem::path& finalPath);

class AtomicOutputPath {
 public:
  // `suffix` ends the temporary name: "<name>.<pid>-<n><suffix>", unique within this process.
  explicit AtomicOutputPath(std::filesystem::path finalPath, const char* suffix = ".tmp");
  ~AtomicOutputPath();  // removes the temporary file unless committed
  AtomicOutputPath(const AtomicOutputPath&) = delete;
  AtomicOutputPath& operator=(const AtomicOutputPath&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& final() const { return final_; }

  // Flushes the temporary file to disk and renames it to the final path (throws ImageIoError).
  void commit();
  // Removes the temporary file; the final path is untouched.
  void discard();

 private:
  std::filesystem::path final_;
  std::filesystem::path temporary_;
  bool done_ = false;
};

}  // namespace tessera
