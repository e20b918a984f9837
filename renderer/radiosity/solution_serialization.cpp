#include "renderer/radiosity/solution_serialization.h"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>

#include "renderer/radiosity/byte_stream.h"
#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

constexpr char kMagic[8] = {'T', 'S', 'R', 'A', 'D', 'S', 'O', 'L'};
constexpr uint32_t kVersion = 2;  // 2: report.landed_fraction

}  // namespace

std::vector<uint8_t> serializeSolution(const RadiositySolution& s) {
  ByteWriter w;
  for (char c : kMagic) w.put(c);
  w.put(kVersion);
  w.put(s.key);
  const SolveReport& r = s.report;
  w.put(static_cast<uint8_t>(r.solver));
  w.put(static_cast<uint8_t>(r.method));
  w.put(static_cast<uint8_t>(r.converged ? 1 : 0));
  w.put(r.patches);
  w.put(r.shots);
  w.put(r.rounds);
  w.put(r.iterations);
  w.put(r.rowsComputed);
  w.put(r.raysTraced);
  w.put(r.unshotFraction);
  w.put(r.landedFraction);
  w.put(r.lastChange);
  w.put(r.maxReflectivity);
  w.put(static_cast<uint64_t>(r.message.size()));
  w.bytes.insert(w.bytes.end(), r.message.begin(), r.message.end());
  w.colour(s.ambient);
  w.put(static_cast<uint64_t>(s.patchCount()));
  for (const auto& v : s.patchVertices)
    for (uint32_t index : v) w.put(index);
  w.colours(s.patchRadiosity);
  w.colours(s.patchEmission);
  w.colours(s.patchDirect);
  w.colours(s.patchReflectivity);
  w.put(static_cast<uint64_t>(s.vertexRadiosity.size()));
  w.colours(s.vertexRadiosity);
  w.colours(s.vertexIndirect);
  w.put(static_cast<uint64_t>(s.layout.size()));
  for (const auto& surface : s.layout) {
    w.put(static_cast<uint64_t>(surface.size()));
    for (const TriangleLayout& t : surface) {
      w.put(static_cast<int32_t>(t.divisions));
      w.put(static_cast<int32_t>(t.firstFront));
      w.put(static_cast<int32_t>(t.firstBack));
    }
  }
  return std::move(w.bytes);
}

RadiositySolution deserializeSolution(const std::vector<uint8_t>& bytes) {
  ByteReader r(bytes, "radiosity solution bytes");
  r.need(sizeof(kMagic), "magic");
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw RadiosityError(
        "radiosity solution bytes: offset 0 does not start with 'TSRADSOL'; not a solution");
  for (size_t i = 0; i < sizeof(kMagic); ++i) r.get<char>("magic");
  const uint32_t version = r.get<uint32_t>("version");
  if (version != kVersion)
    throw RadiosityError(
        fmt::format("radiosity solution bytes: version {} at offset 8, this build reads version {}",
                    version, kVersion));
  RadiositySolution s;
  s.key = r.get<uint64_t>("key");
  SolveReport& rep = s.report;
  const uint8_t solver = r.get<uint8_t>("report.solver");
  const uint8_t method = r.get<uint8_t>("report.method");
  if (solver > 1 || method > 1)
    throw RadiosityError(fmt::format(
        "radiosity solution bytes: report.solver = {}, report.method = {}; expected 0 or 1", solver,
        method));
  rep.solver = static_cast<RadiositySolver>(solver);
  rep.method = static_cast<FormFactorMethod>(method);
  rep.converged = r.get<uint8_t>("report.converged") != 0;
  rep.patches = r.get<uint64_t>("report.patches");
  rep.shots = r.get<int64_t>("report.shots");
  rep.rounds = r.get<int64_t>("report.rounds");
  rep.iterations = r.get<int64_t>("report.iterations");
  rep.rowsComputed = r.get<uint64_t>("report.rows_computed");
  rep.raysTraced = r.get<uint64_t>("report.rays_traced");
  rep.unshotFraction = r.get<double>("report.unshot_fraction");
  rep.landedFraction = r.finiteDouble("report.landed_fraction");
  if (rep.landedFraction < 0.0 || rep.landedFraction > 1.0)
    throw RadiosityError(
        fmt::format("radiosity solution bytes: report.landed_fraction {} is outside [0, 1]",
                    rep.landedFraction));
  rep.lastChange = r.get<double>("report.last_change");
  rep.maxReflectivity = r.get<double>("report.max_reflectivity");
  const uint64_t messageSize = r.count("report.message", 1);
  rep.message.assign(reinterpret_cast<const char*>(bytes.data() + r.offset()), messageSize);
  for (uint64_t i = 0; i < messageSize; ++i) r.get<char>("report.message");
  s.ambient = r.colour("ambient");

  const uint64_t patches = r.count("patch_count", 3 * 4 + 4 * 12);
  s.patchVertices.resize(patches);
  for (auto& v : s.patchVertices)
    for (uint32_t& index : v) index = r.get<uint32_t>("patch_vertices");
  s.patchRadiosity = r.colours(patches, "patch_radiosity");
  s.patchEmission = r.colours(patches, "patch_emission");
  s.patchDirect = r.colours(patches, "patch_direct");
  s.patchReflectivity = r.colours(patches, "patch_reflectivity");
  const uint64_t vertices = r.count("vertex_count", 2 * 12);
  s.vertexRadiosity = r.colours(vertices, "vertex_radiosity");
  s.vertexIndirect = r.colours(vertices, "vertex_indirect");
  for (size_t p = 0; p < patches; ++p)
    for (uint32_t index : s.patchVertices[p])
      if (index >= vertices)
        throw RadiosityError(
            fmt::format("radiosity solution bytes: patch {} uses vertex {}, expected < {}", p,
                        index, vertices));
  const uint64_t surfaces = r.count("surface_count", 8);
  s.layout.resize(surfaces);
  for (uint64_t k = 0; k < surfaces; ++k) {
    const uint64_t triangles = r.count("triangle_count", 12);
    s.layout[k].resize(triangles);
    for (uint64_t t = 0; t < triangles; ++t) {
      TriangleLayout& l = s.layout[k][t];
      l.divisions = r.get<int32_t>("layout.divisions");
      l.firstFront = r.get<int32_t>("layout.first_front");
      l.firstBack = r.get<int32_t>("layout.first_back");
      const int64_t cells = static_cast<int64_t>(l.divisions) * l.divisions;
      auto inRange = [&](int32_t first, bool optional) {
        if (optional && first == -1) return true;
        return first >= 0 && first + cells <= static_cast<int64_t>(patches);
      };
      const bool ok = l.divisions == 0 || (l.divisions > 0 && inRange(l.firstFront, false) &&
                                           inRange(l.firstBack, true));
      if (!ok)
        throw RadiosityError(fmt::format(
            "radiosity solution bytes: surface {} triangle {} has layout (divisions {}, first "
            "front {}, first back {}) outside the {} patches",
            k, t, l.divisions, l.firstFront, l.firstBack, patches));
    }
  }
  if (r.offset() != r.size())
    throw RadiosityError(
        fmt::format("radiosity solution bytes: {} unexpected bytes after the end at offset {}",
                    r.size() - r.offset(), r.offset()));
  return s;
}

}  // namespace tessera::radiosity
