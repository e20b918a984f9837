#include "renderer/radiosity/progress_serialization.h"

#include "renderer/radiosity/byte_stream.h"

namespace tessera::radiosity {

namespace {
constexpr char kMagic[8] = {'T', 'S', 'R', 'A', 'D', 'P', 'G', 'S'};
constexpr uint32_t kVersion = 2;  // 2: shot and landed power
}  // namespace

std::vector<uint8_t> serializeProgress(uint64_t key, const ProgressiveProgress& progress) {
  ByteWriter w;
  for (char c : kMagic) w.put(c);
  w.put(kVersion);
  w.put(key);
  w.put(progress.shots);
  w.put(progress.rounds);
  w.put(progress.emitted);
  w.put(progress.unshot);
  w.put(progress.shotPower);
  w.put(progress.landedPower);
  w.put(static_cast<uint8_t>(progress.stopped));
  w.put(static_cast<uint64_t>(progress.state.radiosity.size()));
  w.rgbds(progress.state.radiosity);
  w.rgbds(progress.state.unshot);
  w.rgbds(progress.state.unshotEmission);
  w.rgbds(progress.state.direct);
  return std::move(w.bytes);
}

ProgressiveProgress deserializeProgress(const std::vector<uint8_t>& bytes, uint64_t expectedKey,
                                        size_t patchCount) {
  const char* what = "radiosity progress bytes";
  ByteReader r(bytes, what);
  r.need(sizeof(kMagic), "magic");
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw RadiosityError(fmt::format("{}: offset 0 does not start with 'TSRADPGS'", what));
  for (size_t i = 0; i < sizeof(kMagic); ++i) r.get<char>("magic");
  const uint32_t version = r.get<uint32_t>("version");
  // Version 1 (a master's progress saved before an upgrade) has no shot and landed power: it
  // resumes with none, which the ambient term reads as all of the unshot power landing, as
  // version 1 builds did.
  if (version != kVersion && version != 1)
    throw RadiosityError(
        fmt::format("{}: version {}, this build reads versions 1 and {}", what, version, kVersion));
  const uint64_t key = r.get<uint64_t>("key");
  if (key != expectedKey)
    throw RadiosityError(fmt::format("{}: key {:016x}, expected {:016x}", what, key, expectedKey));
  ProgressiveProgress p;
  p.shots = r.get<int64_t>("shots");
  p.rounds = r.get<int64_t>("rounds");
  p.emitted = r.finiteDouble("emitted");
  p.unshot = r.finiteDouble("unshot");
  if (version >= 2) {
    p.shotPower = r.finiteDouble("shot_power");
    p.landedPower = r.finiteDouble("landed_power");
  }
  p.stopped = r.get<uint8_t>("stopped") != 0;
  const uint64_t n = r.count("patch_count", 4 * 24);
  if (n != patchCount)
    throw RadiosityError(fmt::format("{}: {} patches, expected {}", what, n, patchCount));
  p.state.radiosity = r.rgbds(n, "radiosity");
  p.state.unshot = r.rgbds(n, "unshot");
  p.state.unshotEmission = r.rgbds(n, "unshot_emission");
  p.state.direct = r.rgbds(n, "direct");
  if (r.offset() != r.size())
    throw RadiosityError(fmt::format("{}: {} unexpected bytes at offset {}", what,
                                     r.size() - r.offset(), r.offset()));
  return p;
}

}  // namespace tessera::radiosity
