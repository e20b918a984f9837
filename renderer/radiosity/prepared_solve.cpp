#include "renderer/radiosity/prepared_solve.h"

#include "renderer/radiosity/byte_stream.h"

namespace tessera::radiosity {

namespace {

constexpr char kMagic[8] = {'T', 'S', 'R', 'A', 'D', 'P', 'R', 'P'};
constexpr uint32_t kVersion = 2;  // 2: settings.shooter_group
constexpr const char* kWhat = "radiosity prepared-solve bytes";

void putVector(ByteWriter& w, const Imath::V3f& v) {
  w.put(v.x);
  w.put(v.y);
  w.put(v.z);
}

Imath::V3f getVector(ByteReader& r, const char* field) {
  const float x = r.finite(field), y = r.finite(field), z = r.finite(field);
  return {x, y, z};
}

void putSettings(ByteWriter& w, const RadiositySettings& s) {
  w.put(s.patchSize);
  w.put(static_cast<uint8_t>(s.method));
  w.put(static_cast<int32_t>(s.hemicubeResolution));
  w.put(static_cast<int32_t>(s.hemicubeOrigins));
  w.put(static_cast<int32_t>(s.raySamples));
  w.put(static_cast<uint8_t>(s.solver));
  w.put(s.shootingThreshold);
  w.put(s.maxShots);
  w.put(static_cast<int32_t>(s.shootersPerRound));
  w.put(s.tolerance);
  w.put(static_cast<int32_t>(s.maxIterations));
  w.put(static_cast<uint64_t>(s.rowCacheBytes));
  w.put(static_cast<int32_t>(s.maxMatrixPatches));
  w.put(s.maxPatches);
  w.put(static_cast<int32_t>(s.shooterGroup));
}

RadiositySettings getSettings(ByteReader& r) {
  RadiositySettings s;
  s.patchSize = r.finiteDouble("settings.patch_size");
  const uint8_t method = r.get<uint8_t>("settings.method");
  if (method > 1)
    throw RadiosityError(fmt::format("{}: settings.method {} is not a method", kWhat, method));
  s.method = static_cast<FormFactorMethod>(method);
  s.hemicubeResolution = r.get<int32_t>("settings.hemicube_resolution");
  s.hemicubeOrigins = r.get<int32_t>("settings.hemicube_origins");
  s.raySamples = r.get<int32_t>("settings.ray_samples");
  const uint8_t solver = r.get<uint8_t>("settings.solver");
  if (solver > 1)
    throw RadiosityError(fmt::format("{}: settings.solver {} is not a solver", kWhat, solver));
  s.solver = static_cast<RadiositySolver>(solver);
  s.shootingThreshold = r.finiteDouble("settings.shooting_threshold");
  s.maxShots = r.get<int64_t>("settings.max_shots");
  s.shootersPerRound = r.get<int32_t>("settings.shooters_per_round");
  s.tolerance = r.finiteDouble("settings.tolerance");
  s.maxIterations = r.get<int32_t>("settings.max_iterations");
  s.rowCacheBytes = static_cast<size_t>(r.get<uint64_t>("settings.row_cache_bytes"));
  s.maxMatrixPatches = r.get<int32_t>("settings.max_matrix_patches");
  s.maxPatches = r.get<int64_t>("settings.max_patches");
  s.shooterGroup = r.get<int32_t>("settings.shooter_group");
  try {
    validate(s);
  } catch (const RadiosityError& error) {
    throw RadiosityError(fmt::format("{}: {}", kWhat, error.what()));
  }
  return s;
}

[[noreturn]] void bad(const std::string& what) {
  throw RadiosityError(fmt::format("{}: {}", kWhat, what));
}

}  // namespace

std::vector<uint8_t> serializePreparedSolve(const PreparedSolve& p) {
  ByteWriter w;
  for (char c : kMagic) w.put(c);
  w.put(kVersion);
  w.put(static_cast<uint8_t>(p.needed));
  if (!p.needed) return std::move(w.bytes);
  w.put(p.key);
  putSettings(w, p.settings);
  const PatchMesh& m = p.mesh;
  w.put(static_cast<uint64_t>(m.vertexPositions.size()));
  for (const auto& v : m.vertexPositions) putVector(w, v);
  w.put(static_cast<uint64_t>(m.geometry.size()));
  for (size_t g = 0; g < m.geometry.size(); ++g) {
    for (uint32_t v : m.geometry[g]) w.put(v);
    for (int patch : m.geometryPatches[g]) w.put(static_cast<int32_t>(patch));
  }
  w.put(static_cast<uint64_t>(m.patches.size()));
  for (const Patch& patch : m.patches) {
    w.put(static_cast<int32_t>(patch.surface));
    w.put(static_cast<int32_t>(patch.sourceTriangle));
    w.put(static_cast<int32_t>(patch.geometry));
    w.put(static_cast<uint8_t>(patch.back));
    for (uint32_t v : patch.vertices) w.put(v);
    putVector(w, patch.centre);
    putVector(w, patch.normal);
    w.put(patch.area);
    w.colour(patch.reflectivity);
    w.colour(patch.emission);
  }
  w.put(static_cast<uint64_t>(m.layout.size()));
  for (const auto& surface : m.layout) {
    w.put(static_cast<uint64_t>(surface.size()));
    for (const TriangleLayout& t : surface) {
      w.put(static_cast<int32_t>(t.divisions));
      w.put(static_cast<int32_t>(t.firstFront));
      w.put(static_cast<int32_t>(t.firstBack));
    }
  }
  w.put(static_cast<uint64_t>(m.tJunctions.size()));
  for (const TJunction& j : m.tJunctions) {
    w.put(j.vertex);
    w.put(j.from);
    w.put(j.to);
    w.put(j.t);
  }
  w.put(static_cast<int32_t>(m.degenerateTriangles));
  w.put(m.sceneDiagonal);
  w.put(m.patchSize);
  w.put(static_cast<uint64_t>(p.pointIrradiance.size()));
  w.rgbds(p.pointIrradiance);
  return std::move(w.bytes);
}

PreparedSolve deserializePreparedSolve(const std::vector<uint8_t>& bytes) {
  ByteReader r(bytes, kWhat);
  r.need(sizeof(kMagic), "magic");
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    bad("offset 0 does not start with 'TSRADPRP'");
  for (size_t i = 0; i < sizeof(kMagic); ++i) r.get<char>("magic");
  const uint32_t version = r.get<uint32_t>("version");
  if (version != kVersion)
    bad(fmt::format("version {}, this build reads version {}", version, kVersion));
  PreparedSolve p;
  p.needed = r.get<uint8_t>("needed") != 0;
  if (p.needed) {
    p.key = r.get<uint64_t>("key");
    p.settings = getSettings(r);
    PatchMesh& m = p.mesh;
    const uint64_t vertices = r.count("vertex_count", 12);
    m.vertexPositions.reserve(vertices);
    for (uint64_t i = 0; i < vertices; ++i) m.vertexPositions.push_back(getVector(r, "vertex"));
    const uint64_t geometry = r.count("geometry_count", 20);
    m.geometry.resize(geometry);
    m.geometryPatches.resize(geometry);
    for (uint64_t g = 0; g < geometry; ++g) {
      for (uint32_t& v : m.geometry[g]) v = r.get<uint32_t>("geometry.vertex");
      for (int& patch : m.geometryPatches[g]) patch = r.get<int32_t>("geometry.patch");
    }
    const uint64_t patches = r.count("patch_count", 81);
    m.patches.resize(patches);
    for (uint64_t i = 0; i < patches; ++i) {
      Patch& patch = m.patches[i];
      patch.surface = r.get<int32_t>("patch.surface");
      patch.sourceTriangle = r.get<int32_t>("patch.source_triangle");
      patch.geometry = r.get<int32_t>("patch.geometry");
      patch.back = r.get<uint8_t>("patch.back") != 0;
      for (uint32_t& v : patch.vertices) v = r.get<uint32_t>("patch.vertex");
      patch.centre = getVector(r, "patch.centre");
      patch.normal = getVector(r, "patch.normal");
      patch.area = r.finiteDouble("patch.area");
      patch.reflectivity = r.colour("patch.reflectivity");
      patch.emission = r.colour("patch.emission");
      if (patch.surface < 0 || patch.sourceTriangle < 0 || patch.geometry < 0 ||
          static_cast<uint64_t>(patch.geometry) >= geometry)
        bad(fmt::format("patch {}: surface {}, triangle {} or geometry {} out of range", i,
                        patch.surface, patch.sourceTriangle, patch.geometry));
      for (uint32_t v : patch.vertices)
        if (v >= vertices) bad(fmt::format("patch {}: vertex {} of {}", i, v, vertices));
      if (!(patch.area > 0)) bad(fmt::format("patch {}: area {} is not positive", i, patch.area));
      for (int c = 0; c < 3; ++c) {
        if (!(patch.reflectivity[c] >= 0 && patch.reflectivity[c] < 1))
          bad(fmt::format("patch {}: reflectivity {} outside [0, 1)", i, patch.reflectivity[c]));
        if (!(patch.emission[c] >= 0))
          bad(fmt::format("patch {}: emission {} is negative", i, patch.emission[c]));
      }
    }
    for (uint64_t g = 0; g < geometry; ++g) {
      for (uint32_t v : m.geometry[g])
        if (v >= vertices) bad(fmt::format("geometry {}: vertex {} of {}", g, v, vertices));
      for (int patch : m.geometryPatches[g])
        if (patch < -1 || patch >= static_cast<int64_t>(patches))
          bad(fmt::format("geometry {}: patch {} of {}", g, patch, patches));
    }
    const uint64_t surfaces = r.count("surface_count", 8);
    m.layout.resize(surfaces);
    for (uint64_t s = 0; s < surfaces; ++s) {
      const uint64_t triangles = r.count("triangle_count", 12);
      m.layout[s].resize(triangles);
      for (TriangleLayout& t : m.layout[s]) {
        t.divisions = r.get<int32_t>("layout.divisions");
        t.firstFront = r.get<int32_t>("layout.first_front");
        t.firstBack = r.get<int32_t>("layout.first_back");
        const int64_t count = static_cast<int64_t>(t.divisions) * t.divisions;
        auto fits = [&](int32_t first) {
          return first >= 0 && first + count <= static_cast<int64_t>(patches);
        };
        if (t.divisions < 0 || t.divisions > (1 << 15) ||
            (t.divisions > 0 && (!fits(t.firstFront) || (t.firstBack != -1 && !fits(t.firstBack)))))
          bad(
              fmt::format("surface {}: a triangle's layout ({} divisions from patch {} / {}) "
                          "does not fit {} patches",
                          s, t.divisions, t.firstFront, t.firstBack, patches));
      }
    }
    const uint64_t junctions = r.count("t_junction_count", 16);
    m.tJunctions.resize(junctions);
    for (TJunction& j : m.tJunctions) {
      j.vertex = r.get<uint32_t>("t_junction.vertex");
      j.from = r.get<uint32_t>("t_junction.from");
      j.to = r.get<uint32_t>("t_junction.to");
      j.t = r.finite("t_junction.t");
      if (j.vertex >= vertices || j.from >= vertices || j.to >= vertices)
        bad(fmt::format("a T-junction names vertex {}, {} or {} of {}", j.vertex, j.from, j.to,
                        vertices));
    }
    m.degenerateTriangles = r.get<int32_t>("degenerate_triangles");
    m.sceneDiagonal = r.finiteDouble("scene_diagonal");
    m.patchSize = r.finiteDouble("patch_size");
    m.shooters = groupShooters(m, p.settings.shooterGroup);  // from the mesh, as its builder did
    const uint64_t irradiance = r.count("point_irradiance_count", 24);
    if (irradiance != 0 && irradiance != patches)
      bad(fmt::format("{} point-light irradiances for {} patches", irradiance, patches));
    p.pointIrradiance = r.rgbds(irradiance, "point_irradiance");
  }
  if (r.offset() != r.size())
    bad(fmt::format("{} unexpected bytes at offset {}", r.size() - r.offset(), r.offset()));
  return p;
}

}  // namespace tessera::radiosity
