#include "renderer/radiosity/round_serialization.h"

#include <fmt/format.h>

#include "renderer/radiosity/byte_stream.h"
#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

constexpr char kTaskMagic[8] = {'T', 'S', 'R', 'A', 'D', 'T', 'S', 'K'};
constexpr char kDeltaMagic[8] = {'T', 'S', 'R', 'A', 'D', 'D', 'L', 'T'};
constexpr uint32_t kVersion = 1;

void putHeader(ByteWriter& w, const char (&magic)[8], uint64_t key) {
  for (char c : magic) w.put(c);
  w.put(kVersion);
  w.put(key);
}

uint64_t readHeader(ByteReader& r, const std::vector<uint8_t>& bytes, const char (&magic)[8],
                    const char* what) {
  readMagicAndVersion(r, bytes, magic, kVersion, what);
  return r.get<uint64_t>("key");
}

void putShooters(ByteWriter& w, const std::vector<int>& shooters) {
  w.put(static_cast<uint64_t>(shooters.size()));
  for (int s : shooters) w.put(static_cast<int32_t>(s));
}

std::vector<int> readShooters(ByteReader& r, size_t patches, const char* what) {
  const uint64_t n = r.count("shooter_count", 4);
  std::vector<int> shooters;
  for (uint64_t k = 0; k < n; ++k) {
    const int32_t s = r.get<int32_t>("shooters");
    if (s < 0 || static_cast<size_t>(s) >= patches)
      throw RadiosityError(
          fmt::format("{}: shooter {} is {}, expected a patch in [0, {})", what, k, s, patches));
    shooters.push_back(s);
  }
  return shooters;
}

void expectEnd(const ByteReader& r, const char* what) {
  if (r.offset() != r.size())
    throw RadiosityError(fmt::format("{}: {} unexpected bytes after the end at offset {}", what,
                                     r.size() - r.offset(), r.offset()));
}

}  // namespace

std::vector<uint8_t> serializeRoundTask(const RoundTask& task) {
  ByteWriter w;
  putHeader(w, kTaskMagic, task.key);
  w.put(static_cast<uint64_t>(task.state.radiosity.size()));
  w.rgbds(task.state.radiosity);
  w.rgbds(task.state.unshot);
  w.rgbds(task.state.unshotEmission);
  w.rgbds(task.state.direct);
  putShooters(w, task.shooters);
  return std::move(w.bytes);
}

RoundTask deserializeRoundTask(const std::vector<uint8_t>& bytes) {
  const char* what = "radiosity round task bytes";
  ByteReader r(bytes, what);
  RoundTask task;
  task.key = readHeader(r, bytes, kTaskMagic, what);
  const uint64_t n = r.count("patch_count", 4 * 24);
  task.state.radiosity = r.rgbds(n, "radiosity");
  task.state.unshot = r.rgbds(n, "unshot");
  task.state.unshotEmission = r.rgbds(n, "unshot_emission");
  task.state.direct = r.rgbds(n, "direct");
  task.shooters = readShooters(r, n, what);
  expectEnd(r, what);
  return task;
}

std::vector<uint8_t> serializeRoundDelta(uint64_t key, const RoundDelta& delta) {
  ByteWriter w;
  putHeader(w, kDeltaMagic, key);
  w.put(static_cast<uint64_t>(delta.received.size()));
  w.rgbds(delta.received);
  w.rgbds(delta.receivedDirect);
  putShooters(w, delta.shooters);
  for (const ShotEnergy& e : delta.energy) w.rgbds({e.leaving, e.incident, e.escaped, e.reflected});
  return std::move(w.bytes);
}

RoundDelta deserializeRoundDelta(const std::vector<uint8_t>& bytes, uint64_t expectedKey) {
  const char* what = "radiosity round delta bytes";
  ByteReader r(bytes, what);
  const uint64_t key = readHeader(r, bytes, kDeltaMagic, what);
  if (key != expectedKey)
    throw RadiosityError(fmt::format("{}: key {:016x} belongs to another scene (expected {:016x})",
                                     what, key, expectedKey));
  RoundDelta delta;
  const uint64_t n = r.count("patch_count", 2 * 24);
  delta.received = r.rgbds(n, "received");
  delta.receivedDirect = r.rgbds(n, "received_direct");
  delta.shooters = readShooters(r, n, what);
  for (size_t k = 0; k < delta.shooters.size(); ++k) {
    const auto e = r.rgbds(4, "energy");
    delta.energy.push_back({e[0], e[1], e[2], e[3]});
  }
  expectEnd(r, what);
  return delta;
}

}  // namespace tessera::radiosity
