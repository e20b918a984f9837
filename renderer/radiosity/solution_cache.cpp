#include "renderer/radiosity/solution_cache.h"

#include <spdlog/spdlog.h>

#include <fstream>
#include <iterator>

#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/radiosity/solution_serialization.h"

namespace tessera::radiosity {

SolutionCache::SolutionCache(std::filesystem::path directory) : directory_(std::move(directory)) {}

std::filesystem::path SolutionCache::pathFor(uint64_t key) const {
  return directory_ / ("radiosity-" + keyToHex(key) + ".bin");
}

std::shared_ptr<const RadiositySolution> SolutionCache::find(uint64_t key) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = memory_.find(key); it != memory_.end()) return it->second;
  if (directory_.empty()) return nullptr;
  const std::filesystem::path path = pathFor(key);
  std::ifstream in(path, std::ios::binary);
  if (!in) return nullptr;
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  try {
    auto solution = std::make_shared<const RadiositySolution>(deserializeSolution(bytes));
    if (solution->key != key) {
      spdlog::warn("radiosity cache: {} holds key {}, expected {}; ignored", path.string(),
                   keyToHex(solution->key), keyToHex(key));
      return nullptr;
    }
    memory_[key] = solution;
    return solution;
  } catch (const RadiosityError& e) {
    spdlog::warn("radiosity cache: {} is unreadable ({}); ignored", path.string(), e.what());
    return nullptr;
  }
}

void SolutionCache::store(std::shared_ptr<const RadiositySolution> solution) {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t key = solution->key;
  memory_[key] = solution;
  if (directory_.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  const std::filesystem::path path = pathFor(key);
  const std::filesystem::path temporary = path.string() + ".tmp";
  const std::vector<uint8_t> bytes = serializeSolution(*solution);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      spdlog::warn("radiosity cache: cannot write {}; kept in memory only", temporary.string());
      return;
    }
  }
  std::filesystem::rename(temporary, path, error);
  if (error)
    spdlog::warn("radiosity cache: cannot rename {} into place ({}); kept in memory only",
                 temporary.string(), error.message());
}

std::shared_ptr<const RadiositySolution> SolutionCache::findOrSolve(
    uint64_t key, const std::function<RadiositySolution()>& solve) {
  if (auto found = find(key)) return found;
  std::promise<std::shared_ptr<const RadiositySolution>> promise;
  {
    std::unique_lock<std::mutex> lock(solvingMutex_);
    if (auto it = solving_.find(key); it != solving_.end()) {
      auto pending = it->second;
      lock.unlock();
      return pending.get();  // rethrows the solver's error to every waiter
    }
    // Stored between our find() and here: no solve needed.
    if (auto found = find(key)) return found;
    solving_.emplace(key, promise.get_future().share());
  }
  struct Done {
    SolutionCache& cache;
    uint64_t key;
    ~Done() {
      std::lock_guard<std::mutex> lock(cache.solvingMutex_);
      cache.solving_.erase(key);
    }
  } done{*this, key};
  try {
    auto solution = std::make_shared<const RadiositySolution>(solve());
    store(solution);
    promise.set_value(solution);
    return solution;
  } catch (...) {
    promise.set_exception(std::current_exception());
    throw;
  }
}

}  // namespace tessera::radiosity
