#include "renderer/radiosity/round_partial.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/byte_stream.h"
#include "renderer/radiosity/fixed_point.h"
#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

constexpr char kInputMagic[8] = {'T', 'S', 'R', 'A', 'D', 'R', 'I', 'N'};
constexpr char kPartialMagic[8] = {'T', 'S', 'R', 'A', 'D', 'P', 'R', 'T'};
constexpr uint32_t kVersion = 2;
void putHeader(ByteWriter& w, const char (&magic)[8], uint64_t key, int64_t round) {
  for (char c : magic) w.put(c);
  w.put(kVersion);
  w.put(key);
  w.put(round);
}

void readHeader(ByteReader& r, const std::vector<uint8_t>& bytes, const char (&magic)[8],
                const char* what, uint64_t& key, int64_t& round) {
  readMagicAndVersion(r, bytes, magic, kVersion, what);
  key = r.get<uint64_t>("key");
  round = r.get<int64_t>("round");
}

// Zigzag LEB128: most sums are small or zero, so a round's bytes shrink by about half.
void putFixed(ByteWriter& w, FixedSum v) {
  __extension__ typedef unsigned __int128 U128;
  U128 z = (static_cast<U128>(v) << 1) ^ static_cast<U128>(v >> 127);
  do {
    uint8_t byte = static_cast<uint8_t>(z & 0x7f);
    z >>= 7;
    if (z) byte |= 0x80;
    w.put(byte);
  } while (z);
}

FixedSum getFixed(ByteReader& r, const char* field) {
  __extension__ typedef unsigned __int128 U128;
  U128 z = 0;
  for (int shift = 0;; shift += 7) {
    if (shift > 126)
      throw RadiosityError(
          fmt::format("'{}' at offset {}: varint longer than 128 bits", field, r.offset()));
    const uint8_t byte = r.get<uint8_t>(field);
    z |= static_cast<U128>(byte & 0x7f) << shift;
    if (!(byte & 0x80)) break;
  }
  return static_cast<FixedSum>((z >> 1) ^ (~(z & 1) + 1));
}

void expectEnd(const ByteReader& r, const char* what) {
  if (r.offset() != r.size())
    throw RadiosityError(fmt::format("{}: {} unexpected bytes after the end at offset {}", what,
                                     r.size() - r.offset(), r.offset()));
}

}  // namespace

int RoundInput::exponent() const {
  int e = std::numeric_limits<int>::min();
  for (const RgbD& u : unshot)
    for (int c = 0; c < 3; ++c)
      if (u[c] != 0.0 && std::isfinite(u[c])) e = std::max(e, std::ilogb(u[c]));
  return e == std::numeric_limits<int>::min() ? 0 : e + 1;
}

RoundInput makeRoundInput(const PatchMesh& mesh, uint64_t key, int64_t round,
                          const RadiosityState& state, std::vector<int> shooters) {
  RoundInput input;
  input.key = key;
  input.round = round;
  const ShooterGroups& groups = mesh.shooters;
  const size_t n = groups.size();
  if (state.unshot.size() != mesh.patches.size())
    throw RadiosityError(fmt::format("shooting round: a state of {} patches for a mesh of {}",
                                     state.unshot.size(), mesh.patches.size()));
  std::vector<char> listed(n, 0);
  for (int s : shooters) {
    if (s < 0 || static_cast<size_t>(s) >= n)
      throw RadiosityError(
          fmt::format("shooting round: shooter {} is not a shooter group (expected 0..{})", s, n));
    if (listed[s])
      throw RadiosityError(fmt::format("shooting round: shooter {} is listed twice", s));
    listed[s] = 1;
    if (groups.groups[s].memberCount == 1) {
      const uint32_t p = *groups.begin(s);
      input.unshot.push_back(state.unshot[p]);
      input.unshotEmission.push_back(state.unshotEmission[p]);
      continue;
    }
    // The members' power over the group's area: the group shoots what they would have.
    RgbD unshot(0.0), emission(0.0);
    for (const uint32_t* m = groups.begin(s); m != groups.end(s); ++m) {
      unshot += state.unshot[*m] * mesh.patches[*m].area;
      emission += state.unshotEmission[*m] * mesh.patches[*m].area;
    }
    input.unshot.push_back(unshot / groups.groups[s].area);
    input.unshotEmission.push_back(emission / groups.groups[s].area);
  }
  input.shooters = std::move(shooters);
  return input;
}

std::vector<uint32_t> partShooters(const RoundInput& input, uint32_t part, uint32_t parts) {
  if (parts == 0 || part >= parts)
    throw RadiosityError(
        fmt::format("shooting round {}: part {} of {} does not exist", input.round, part, parts));
  std::vector<uint32_t> positions;
  for (uint32_t k = 0; k < input.shooters.size(); ++k)
    if (static_cast<uint32_t>(input.shooters[k]) % parts == part) positions.push_back(k);
  return positions;
}

RoundPartial shootPartial(const PatchMesh& mesh, const FormFactorRows& rows,
                          const RoundInput& input, uint32_t part, uint32_t parts) {
  const size_t n = mesh.patches.size();
  const size_t groups = mesh.shooters.size();
  for (int shooter : input.shooters)
    if (shooter < 0 || static_cast<size_t>(shooter) >= groups)
      throw RadiosityError(fmt::format(
          "shooting round: shooter {} is not a shooter group (expected 0..{})", shooter, groups));
  const std::vector<uint32_t> positions = partShooters(input, part, parts);
  const int exponent = input.exponent();
  const uint32_t count = static_cast<uint32_t>(positions.size());
  // Rows first (computed in parallel when not cached), then per shot over the patches its row
  // sees: its energy, summed in patch order, and its fixed-point contribution to each receiver.
  // The energy's order is fixed and integer sums do not depend on order, so the bits do not
  // depend on the threads.
  // Rows of a solve on one machine are nearly always cached by then (the solver prefetches
  // them): fetched on this thread, a round does not wait for another thread to be scheduled.
  std::vector<std::shared_ptr<const FormFactorRow>> shotRows(count);
  std::vector<uint32_t> missing;
  for (uint32_t k = 0; k < count; ++k)
    if (!rows.isCached(input.shooters[positions[k]]))
      missing.push_back(k);
    else
      shotRows[k] = rows.row(input.shooters[positions[k]]);
  tbb::parallel_for(size_t{0}, missing.size(), [&](size_t m) {
    shotRows[missing[m]] = rows.row(input.shooters[positions[missing[m]]]);
  });
  const auto contribution = [&](uint32_t k, size_t j, const RgbD& unshot) {
    const Patch& receiver = mesh.patches[j];
    const double scale = shotRows[k]->toPatch[j] *
                         mesh.shooters.groups[input.shooters[positions[k]]].area / receiver.area;
    return times(toRgbD(receiver.reflectivity), unshot) * scale;
  };
  RoundPartial partial;
  partial.key = input.key;
  partial.round = input.round;
  partial.part = part;
  partial.parts = parts;
  partial.energy.resize(count);
  // Each shot adds to the receivers its row sees, into one accumulator per thread (summed at
  // the end: integer sums, exact in any order), and sums its energy over them in patch order.
  // Most shooters have no emission left: their direct contributions are zeros and are skipped.
  // A round's shots are a few thousand contributions each: chunks of at least kChunk keep
  // small rounds on one thread, where a parallel loop costs more than it saves.
  const FixedScale fixed(exponent);
  struct Sums {
    std::vector<FixedSum> received, direct;
  };
  tbb::enumerable_thread_specific<Sums> perThread([n] {
    return Sums{std::vector<FixedSum>(3 * n, 0), std::vector<FixedSum>(3 * n, 0)};
  });
  size_t contributions = 0;
  for (const auto& row : shotRows) contributions += row->seen.size();
  constexpr size_t kChunk = 32768;
  const size_t grain = std::max<size_t>(1, kChunk * count / std::max<size_t>(contributions, 1));
  tbb::parallel_for(
      tbb::blocked_range<uint32_t>(0, count, grain),
      [&](const tbb::blocked_range<uint32_t>& range) {
        Sums& sums = perThread.local();
        for (uint32_t k = range.begin(); k != range.end(); ++k) {
          const RgbD& unshot = input.unshot[positions[k]];
          const RgbD& emission = input.unshotEmission[positions[k]];
          const bool shootsEmission = emission.x != 0.0 || emission.y != 0.0 || emission.z != 0.0;
          const FormFactorRow& row = *shotRows[k];
          ShotEnergy& energy = partial.energy[k];
          double incidentFraction = 0.0;
          for (uint32_t j : row.seen) {
            incidentFraction += row.toPatch[j];
            const RgbD received = contribution(k, j, unshot);
            energy.reflected += received * mesh.patches[j].area;
            for (int c = 0; c < 3; ++c) sums.received[3 * j + c] += fixed(received[c]);
            if (!shootsEmission) continue;
            const RgbD direct = contribution(k, j, emission);
            for (int c = 0; c < 3; ++c) sums.direct[3 * j + c] += fixed(direct[c]);
          }
          const double shooterArea = mesh.shooters.groups[input.shooters[positions[k]]].area;
          energy.leaving = unshot * shooterArea;
          energy.incident = unshot * (shooterArea * incidentFraction);
          energy.escaped = unshot * (shooterArea * row.escaped);
        }
      });
  partial.received.assign(3 * n, 0);
  partial.direct.assign(3 * n, 0);
  for (const Sums& sums : perThread)
    for (size_t i = 0; i < 3 * n; ++i) {
      partial.received[i] += sums.received[i];
      partial.direct[i] += sums.direct[i];
    }
  return partial;
}

RoundDelta mergePartials(const RoundInput& input, std::vector<RoundPartial> partials,
                         size_t patchCount) {
  std::sort(partials.begin(), partials.end(),
            [](const RoundPartial& a, const RoundPartial& b) { return a.part < b.part; });
  const uint32_t parts = partials.empty() ? 0 : partials.front().parts;
  if (partials.size() != parts)
    throw RadiosityError(fmt::format("merging round {}: {} parts of a split into {}", input.round,
                                     partials.size(), parts));
  std::vector<FixedSum> received(3 * patchCount, 0), direct(3 * patchCount, 0);
  RoundDelta delta;
  delta.shooters = input.shooters;
  delta.energy.resize(input.shooters.size());
  for (uint32_t index = 0; index < partials.size(); ++index) {
    const RoundPartial& p = partials[index];
    if (p.key != input.key || p.round != input.round)
      throw RadiosityError(
          fmt::format("merging round {}: a part belongs to round {} of key {:016x}", input.round,
                      p.round, p.key));
    if (p.parts != parts || p.part != index)
      throw RadiosityError(
          fmt::format("merging round {}: part {} of {} where part {} of {} was due", input.round,
                      p.part, p.parts, index, parts));
    const std::vector<uint32_t> positions = partShooters(input, p.part, p.parts);
    if (p.received.size() != 3 * patchCount || p.direct.size() != 3 * patchCount ||
        p.energy.size() != positions.size())
      throw RadiosityError(fmt::format("merging round {}: part {} of {} has the wrong size",
                                       input.round, p.part, p.parts));
    for (size_t i = 0; i < received.size(); ++i) {
      received[i] += p.received[i];
      direct[i] += p.direct[i];
    }
    // Back in the round's order, as a single part would have them.
    for (size_t k = 0; k < positions.size(); ++k) delta.energy[positions[k]] = p.energy[k];
  }
  if (parts == 0 && !input.shooters.empty())
    throw RadiosityError(fmt::format("merging round {}: no part", input.round));
  const FixedUnscale unscale(input.exponent());
  delta.received.resize(patchCount);
  delta.receivedDirect.resize(patchCount);
  for (size_t j = 0; j < patchCount; ++j)
    for (int c = 0; c < 3; ++c) {
      delta.received[j][c] = unscale(received[3 * j + c]);
      delta.receivedDirect[j][c] = unscale(direct[3 * j + c]);
    }
  return delta;
}

std::vector<uint8_t> serializeRoundInput(const RoundInput& input) {
  ByteWriter w;
  putHeader(w, kInputMagic, input.key, input.round);
  w.put(static_cast<uint64_t>(input.shooters.size()));
  for (int s : input.shooters) w.put(static_cast<int32_t>(s));
  w.rgbds(input.unshot);
  w.rgbds(input.unshotEmission);
  return std::move(w.bytes);
}

RoundInput deserializeRoundInput(const std::vector<uint8_t>& bytes, size_t shooterCount) {
  const char* what = "radiosity round input bytes";
  ByteReader r(bytes, what);
  RoundInput input;
  readHeader(r, bytes, kInputMagic, what, input.key, input.round);
  const uint64_t count = r.count("shooter_count", 4 + 2 * 24);
  std::vector<char> listed(shooterCount, 0);
  for (uint64_t k = 0; k < count; ++k) {
    const int32_t s = r.get<int32_t>("shooters");
    if (s < 0 || static_cast<size_t>(s) >= shooterCount || listed[s])
      throw RadiosityError(
          fmt::format("{}: shooter {} is {}, expected a distinct shooter group in [0, {})", what, k,
                      s, shooterCount));
    listed[s] = 1;
    input.shooters.push_back(s);
  }
  input.unshot = r.rgbds(count, "unshot");
  input.unshotEmission = r.rgbds(count, "unshot_emission");
  expectEnd(r, what);
  return input;
}

std::vector<uint8_t> serializeRoundPartial(const RoundPartial& partial) {
  ByteWriter w;
  putHeader(w, kPartialMagic, partial.key, partial.round);
  w.put(partial.part);
  w.put(partial.parts);
  w.put(static_cast<uint64_t>(partial.received.size() / 3));
  for (FixedSum v : partial.received) putFixed(w, v);
  for (FixedSum v : partial.direct) putFixed(w, v);
  for (const ShotEnergy& e : partial.energy)
    w.rgbds({e.leaving, e.incident, e.escaped, e.reflected});
  return std::move(w.bytes);
}

RoundPartial deserializeRoundPartial(const std::vector<uint8_t>& bytes, const RoundInput& input,
                                     uint32_t part, uint32_t parts, size_t patchCount) {
  const char* what = "radiosity round partial bytes";
  ByteReader r(bytes, what);
  RoundPartial p;
  readHeader(r, bytes, kPartialMagic, what, p.key, p.round);
  if (p.key != input.key || p.round != input.round)
    throw RadiosityError(
        fmt::format("{}: round {} of key {:016x}, expected round {} of key {:016x}", what, p.round,
                    p.key, input.round, input.key));
  p.part = r.get<uint32_t>("part");
  p.parts = r.get<uint32_t>("parts");
  if (p.part != part || p.parts != parts)
    throw RadiosityError(fmt::format("{}: part {} of {}, expected part {} of {}", what, p.part,
                                     p.parts, part, parts));
  const uint64_t n = r.count("patch_count", 6);
  if (n != patchCount)
    throw RadiosityError(fmt::format("{}: {} patches, expected {}", what, n, patchCount));
  p.received.resize(3 * n);
  p.direct.resize(3 * n);
  for (auto& v : p.received) v = getFixed(r, "received");
  for (auto& v : p.direct) v = getFixed(r, "direct");
  const size_t shots = partShooters(input, part, parts).size();
  for (size_t k = 0; k < shots; ++k) {
    const auto e = r.rgbds(4, "energy");
    p.energy.push_back({e[0], e[1], e[2], e[3]});
  }
  expectEnd(r, what);
  return p;
}

}  // namespace tessera::radiosity
