#pragma once
// What the radiosity solver needs to know about one surface of the scene, independent of the
// scene loader: a triangle mesh in world space with one diffuse material and an emission.
// The renderer converts its scene into a list of these; the index in that list is the
// `surface` id used by patches and by radiosity lookups.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tessera::radiosity {

struct RadiositySurface {
  // For messages ("surface 3 'floor'").
  std::string name;
  // World-space positions and triangles (indices into positions). The front side of a triangle
  // faces (p1 - p0) x (p2 - p0).
  std::vector<Imath::V3f> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
  // Diffuse reflectivity per channel, each in [0, 1).
  Imath::C3f reflectivity{0.0f, 0.0f, 0.0f};
  // Emitted exitance in W/m^2 per channel (the caller converts radiance L as E = pi L).
  Imath::C3f emission{0.0f, 0.0f, 0.0f};
  // Both sides reflect (and emit, if emission is set). Each side becomes its own patches.
  bool twoSided = false;
};

}  // namespace tessera::radiosity
