#pragma once
// Solutions by key, in memory and optionally in a directory (one file per key, written to a
// temporary name and renamed, so a reader never sees half a file). A static animation is then
// solved once, and a restarted master does not solve again. Thread-safe.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>

#include "renderer/radiosity/radiosity_solution.h"

namespace tessera::radiosity {

class SolutionCache {
 public:
  // An empty directory keeps solutions in memory only.
  explicit SolutionCache(std::filesystem::path directory = {});

  // The solution for `key`, from memory or disk, or null. A file that does not deserialise, or
  // whose key differs, is ignored (and logged): the cache never returns a wrong solution.
  std::shared_ptr<const RadiositySolution> find(uint64_t key);
  void store(std::shared_ptr<const RadiositySolution> solution);
  // find(key), or solve() then store. Concurrent calls for one key solve once: the others wait
  // for that solution (local-farm workers preparing the same frame share one solve).
  std::shared_ptr<const RadiositySolution> findOrSolve(
      uint64_t key, const std::function<RadiositySolution()>& solve);

  std::filesystem::path pathFor(uint64_t key) const;

 private:
  std::filesystem::path directory_;
  std::mutex mutex_;
  std::map<uint64_t, std::shared_ptr<const RadiositySolution>> memory_;
  std::mutex solvingMutex_;
  std::map<uint64_t, std::shared_future<std::shared_ptr<const RadiositySolution>>> solving_;
};

}  // namespace tessera::radiosity
