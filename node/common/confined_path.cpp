#include "node/common/confined_path.h"

#include "node/common/invalid_job.h"

namespace tessera::node {

std::filesystem::path confinedPath(const std::filesystem::path& root, const std::string& relative,
                                   const std::string& field, bool allowEmpty) {
  if (relative.empty()) {
    if (allowEmpty) return root;
    throw InvalidJob(field, "must not be empty");
  }
  if (relative.find('\0') != std::string::npos) throw InvalidJob(field, "contains a NUL byte");
  const std::filesystem::path path(relative);
  if (path.is_absolute() || path.has_root_name() || path.has_root_directory())
    throw InvalidJob(field, "'" + relative + "' must be relative to the master's root");
  for (const auto& part : path)
    if (part == "..") throw InvalidJob(field, "'" + relative + "' must not contain '..'");
  return (root / path).lexically_normal();
}

}  // namespace tessera::node
