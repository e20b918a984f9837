#pragma once
// Wavefront OBJ/MTL import (tinyobjloader): triangulated, de-indexed to one vertex per distinct
// (position, normal, uv) triple, with MTL materials converted to scene materials.
#include <Imath/ImathVec.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tessera/v1/scene.pb.h"

namespace tessera {

struct ObjModel {
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;    // empty, or one per position
  std::vector<Imath::V2f> uvs;        // empty, or one per position
  std::vector<uint32_t> indices;      // three per triangle
  std::vector<int> triangleMaterial;  // index into materials, or -1 for the default material
  std::vector<v1::Material> materials;
  // The MTL libraries read (relative to the OBJ's directory): per `mtllib` line the first of
  // its file names that loads, as tinyobjloader tries them.
  std::vector<std::string> mtlLibraries;
};

// Throws SceneError naming the file (and line, where tinyobjloader gives it). The OBJ and the
// MTL libraries it names are read under confinedPath's rule beneath `assetRoot` (empty: the
// OBJ's own directory); a library that is missing is only a warning, one that leaves the root
// is an error.
ObjModel importObj(const std::filesystem::path& path, const std::filesystem::path& assetRoot = {});

// The MTL -> scene material mapping: Kd, Ks, Ns, Ni, d/Tr, Tf, Ke, illum (3: mirror;
// 4, 6, 7, 9: dielectric). importObj adds map_Kd, map_Ks, map_Ns, bump/map_bump (with -bm as
// bump_scale) and norm, with paths relative to the OBJ file's directory.
v1::Material materialFromMtl(const std::string& name, const float kd[3], const float ks[3],
                             const float tf[3], const float ke[3], float ns, float ni,
                             float dissolve, int illum);

}  // namespace tessera
