#include "node/cli/output_fetch.h"

#include <fmt/format.h>

#include <fstream>
#include <system_error>

#include "node/common/content_hash.h"

namespace tessera::node {
namespace {

// The master names files relative to its output root; they must stay beneath DIR here too.
std::filesystem::path localPath(const std::filesystem::path& directory, const std::string& path) {
  const std::filesystem::path relative = std::filesystem::path(path).lexically_normal();
  bool escapes = relative.empty() || relative.is_absolute();
  for (const auto& part : relative) escapes = escapes || part == "..";
  if (escapes)
    throw std::runtime_error(
        fmt::format("path: the master named '{}', which would leave {}", path, directory.string()));
  return directory / relative;
}

std::string hashOfFile(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
  ContentHasher hasher;
  std::string buffer(1u << 20, '\0');
  while (stream) {
    stream.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hasher.update(std::string_view(buffer.data(), static_cast<size_t>(stream.gcount())));
  }
  return hasher.finish();
}

bool presentWithHash(const std::filesystem::path& file, const v1::OutputFile& expected) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) return false;
  if (std::filesystem::file_size(file, error) != expected.size() || error) return false;
  return hashOfFile(file) == expected.content_hash();
}

}  // namespace

std::string fetchDirectoryProblem(const std::filesystem::path& directory) {
  std::error_code error;
  for (std::filesystem::path p = std::filesystem::absolute(directory, error).lexically_normal();
       !p.empty(); p = p.parent_path()) {
    const std::filesystem::file_status status = std::filesystem::status(p, error);
    if (std::filesystem::exists(status))
      return std::filesystem::is_directory(status)
                 ? ""
                 : fmt::format("'{}' is not a directory", p.string());
    if (p == p.parent_path()) break;
  }
  return "";
}

FetchReport fetchJobOutputs(FarmClient& client, const std::string& jobId,
                            const std::filesystem::path& directory,
                            const std::function<void(const std::string&)>& progress) {
  FetchReport report;
  for (const v1::OutputFile& file : client.listOutputs(jobId)) {
    const std::filesystem::path target = localPath(directory, file.path());
    if (presentWithHash(target, file)) {
      report.skipped++;
      if (progress) progress(fmt::format("{} already present", target.string()));
      continue;
    }
    std::filesystem::create_directories(target.parent_path());
    const std::filesystem::path part = target.string() + ".part";
    // A partial download continues; one that does not hash right is fetched again whole, once.
    for (int attempt = 0;; ++attempt) {
      std::error_code error;
      uint64_t offset = std::filesystem::exists(part, error) && attempt == 0
                            ? std::filesystem::file_size(part, error)
                            : 0;
      if (error || offset > file.size()) offset = 0;
      std::ofstream out(
          part, offset > 0 ? std::ios::binary | std::ios::app : std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error(fmt::format("{}: cannot write", part.string()));
      client.fetchOutput(jobId, file.path(), offset, [&](const std::string& chunk) {
        out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
        report.bytesReceived += chunk.size();
        report.chunks++;
      });
      out.close();
      if (!out) throw std::runtime_error(fmt::format("{}: cannot write", part.string()));
      const std::string hash = hashOfFile(part);
      if (hash == file.content_hash()) break;
      if (attempt > 0)
        throw std::runtime_error(fmt::format(
            "{}: content_hash: received {} twice, the master listed {} (did the frame change "
            "meanwhile? fetch again)",
            file.path(), hash, file.content_hash()));
    }
    std::filesystem::rename(part, target);
    report.fetched++;
    if (progress) progress(fmt::format("{} fetched ({} bytes)", target.string(), file.size()));
  }
  return report;
}

}  // namespace tessera::node
