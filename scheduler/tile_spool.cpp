#include "scheduler/tile_spool.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "renderer/image_io/atomic_output_path.h"

namespace tessera::scheduler {

TileSpool::TileSpool(std::filesystem::path directory) : directory_(std::move(directory)) {
  std::filesystem::create_directories(directory_);
}

std::filesystem::path TileSpool::path(const std::string& jobId, TaskId taskId) const {
  return directory_ / jobId / (std::to_string(taskId) + ".exr");
}

void TileSpool::write(const std::string& jobId, TaskId taskId, std::string_view bytes) const {
  const std::filesystem::path target = path(jobId, taskId);
  std::filesystem::create_directories(target.parent_path());
  AtomicOutputPath output(target);
  {
    std::ofstream file(output.temporary(), std::ios::binary | std::ios::trunc);
    file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!file) throw std::runtime_error("cannot write spooled tile " + target.string());
  }
  output.commit();
}

std::string TileSpool::read(const std::string& jobId, TaskId taskId) const {
  const std::filesystem::path source = path(jobId, taskId);
  std::ifstream file(source, std::ios::binary);
  if (!file) throw std::runtime_error("spooled tile " + source.string() + " is missing");
  return std::string(std::istreambuf_iterator<char>(file), {});
}

void TileSpool::removeJob(const std::string& jobId) const {
  std::error_code ignored;  // a spool left behind wastes disk but breaks nothing
  std::filesystem::remove_all(directory_ / jobId, ignored);
}

}  // namespace tessera::scheduler
