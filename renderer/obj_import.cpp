#include "renderer/obj_import.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "renderer/scene_error.h"
#include "renderer/util/confined_path.h"

namespace tessera {
namespace {
void setRgb(v1::Rgb* out, const float v[3]) {
  out->set_r(v[0]);
  out->set_g(v[1]);
  out->set_b(v[2]);
}
// Texture maps as MTL names them; paths stay relative to the OBJ's directory (the caller
// rebases them onto the scene's asset root).
void addMtlTextures(const tinyobj::material_t& mat, v1::Material* m) {
  m->set_map_kd(mat.diffuse_texname);
  m->set_map_ks(mat.specular_texname);
  m->set_map_ns(mat.specular_highlight_texname);
  m->set_bump(mat.bump_texname);
  m->set_normal_map(mat.normal_texname);
  if (!mat.bump_texname.empty() && mat.bump_texopt.bump_multiplier != 1.0f)
    m->set_bump_scale(mat.bump_texopt.bump_multiplier);
}
// Opens `mtllib` files relative to the OBJ, beneath the asset root only.
class ConfinedMaterialReader : public tinyobj::MaterialReader {
 public:
  ConfinedMaterialReader(std::filesystem::path root, std::filesystem::path directory)
      : root_(std::move(root)), directory_(std::move(directory)) {}

  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* materialMap, std::string* warning,
                  std::string* error) override {
    const std::filesystem::path file = (directory_ / name).lexically_normal();
    struct stat info {};
    if (::lstat(file.c_str(), &info) != 0) return false;  // tinyobjloader warns and goes on
    try {
      std::istringstream text(readConfined(root_, file.string(), "mtllib " + name));
      tinyobj::LoadMtl(materialMap, materials, &text, warning, error);
      if (std::find(loaded_.begin(), loaded_.end(), name) == loaded_.end()) loaded_.push_back(name);
      return true;
    } catch (const ConfinedPathError& refused) {
      refused_ = refused.what();
      return false;
    }
  }
  const std::string& refused() const { return refused_; }
  // The libraries read, as the OBJ names them, in first-use order.
  const std::vector<std::string>& loaded() const { return loaded_; }

 private:
  std::filesystem::path root_;
  std::filesystem::path directory_;
  std::string refused_;
  std::vector<std::string> loaded_;
};

}  // namespace

v1::Material materialFromMtl(const std::string& name, const float kd[3], const float ks[3],
                             const float tf[3], const float ke[3], float ns, float ni,
                             float dissolve, int illum) {
  v1::Material m;
  m.set_name(name);
  setRgb(m.mutable_diffuse(), kd);
  setRgb(m.mutable_specular(), ks);
  setRgb(m.mutable_emission(), ke);
  m.set_shininess(ns > 0 ? ns : 0);
  if (ni >= 1.0f) m.set_ior(ni);
  bool glassIllum = illum == 4 || illum == 6 || illum == 7 || illum == 9;
  float t[3] = {0, 0, 0};
  bool hasTf = tf[0] > 0 || tf[1] > 0 || tf[2] > 0;
  // tinyobjloader defaults Tf to 1 1 1 when absent; it only means transmission for glass illums.
  if (glassIllum) {
    for (int i = 0; i < 3; ++i) t[i] = hasTf ? tf[i] : 1.0f;
    if (dissolve < 1.0f && !hasTf)
      for (int i = 0; i < 3; ++i) t[i] = 1.0f - dissolve;
  } else if (dissolve < 1.0f) {
    for (int i = 0; i < 3; ++i) t[i] = 1.0f - dissolve;
  }
  for (float& v : t) v = std::clamp(v, 0.0f, 1.0f);
  setRgb(m.mutable_transmission(), t);
  if (illum == 3 || illum == 5) m.set_mirror(true);
  // Clamp reflectivities into the validated range; MTL files in the wild exceed it.
  auto clamp01 = [](v1::Rgb* c, float hi) {
    c->set_r(std::clamp<double>(c->r(), 0, hi));
    c->set_g(std::clamp<double>(c->g(), 0, hi));
    c->set_b(std::clamp<double>(c->b(), 0, hi));
  };
  clamp01(m.mutable_diffuse(), 0.999);
  clamp01(m.mutable_specular(), 1.0);
  return m;
}

ObjModel importObj(const std::filesystem::path& path, const std::filesystem::path& assetRoot) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw SceneError(fmt::format("{}: no such OBJ file", path.string()));
  const std::filesystem::path directory = std::filesystem::absolute(path).parent_path();
  const std::filesystem::path root = assetRoot.empty() ? directory : assetRoot;
  std::istringstream objText;
  try {
    objText.str(readConfined(root, std::filesystem::absolute(path).string(), path.string()));
  } catch (const ConfinedPathError& refused) {
    throw SceneError(refused.what());
  }
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, err;
  ConfinedMaterialReader materialReader(root, directory);
  const bool parsed =
      tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &err, &objText, &materialReader);
  if (!materialReader.refused().empty())
    throw SceneError(fmt::format("{}: {}", path.string(), materialReader.refused()));
  if (!parsed) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw SceneError(fmt::format("{}: cannot read OBJ: {}", path.string(), err));
  }
  ObjModel model;
  model.mtlLibraries = materialReader.loaded();
  for (const auto& mat : materials) {
    model.materials.push_back(materialFromMtl(mat.name, mat.diffuse, mat.specular,
                                              mat.transmittance, mat.emission, mat.shininess,
                                              mat.ior, mat.dissolve, mat.illum));
    addMtlTextures(mat, &model.materials.back());
  }
  bool anyNormals = !attrib.normals.empty();
  bool anyUvs = !attrib.texcoords.empty();
  std::map<std::tuple<int, int, int>, uint32_t> vertexOf;
  size_t nv = attrib.vertices.size() / 3;
  const size_t nn = attrib.normals.size() / 3;
  const size_t nt = attrib.texcoords.size() / 2;
  for (const auto& shape : shapes) {
    const auto& mesh = shape.mesh;
    size_t offset = 0;
    for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
      size_t fv = mesh.num_face_vertices[f];
      if (fv != 3) {
        offset += fv;
        continue;  // lines or points after triangulation: not surfaces
      }
      for (size_t k = 0; k < 3; ++k) {
        const auto& idx = mesh.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<size_t>(idx.vertex_index) >= nv)
          throw SceneError(fmt::format("{}: shape '{}' face {} refers to vertex {} of {}",
                                       path.string(), shape.name, f, idx.vertex_index + 1, nv));
        // tinyobjloader checks neither normal nor texture indices.
        if (idx.normal_index >= 0 && static_cast<size_t>(idx.normal_index) >= nn)
          throw SceneError(fmt::format("{}: shape '{}' face {} refers to normal {} of {}",
                                       path.string(), shape.name, f, idx.normal_index + 1, nn));
        if (idx.texcoord_index >= 0 && static_cast<size_t>(idx.texcoord_index) >= nt)
          throw SceneError(
              fmt::format("{}: shape '{}' face {} refers to texture coordinate {} of {}",
                          path.string(), shape.name, f, idx.texcoord_index + 1, nt));
        auto key = std::make_tuple(idx.vertex_index, idx.normal_index, idx.texcoord_index);
        auto it = vertexOf.find(key);
        if (it == vertexOf.end()) {
          uint32_t id = static_cast<uint32_t>(model.positions.size());
          const float* p = &attrib.vertices[3 * idx.vertex_index];
          Imath::V3f pos(p[0], p[1], p[2]);
          if (!std::isfinite(pos.x) || !std::isfinite(pos.y) || !std::isfinite(pos.z))
            throw SceneError(fmt::format("{}: shape '{}' vertex {} has a non-finite coordinate",
                                         path.string(), shape.name, idx.vertex_index + 1));
          model.positions.push_back(pos);
          if (anyNormals) {
            Imath::V3f n(0, 0, 0);
            if (idx.normal_index >= 0) {
              const float* q = &attrib.normals[3 * idx.normal_index];
              n = Imath::V3f(q[0], q[1], q[2]);
            }
            model.normals.push_back(n);
          }
          if (anyUvs) {
            Imath::V2f uv(0, 0);
            if (idx.texcoord_index >= 0) {
              const float* q = &attrib.texcoords[2 * idx.texcoord_index];
              uv = Imath::V2f(q[0], q[1]);
            }
            model.uvs.push_back(uv);
          }
          it = vertexOf.emplace(key, id).first;
        }
        model.indices.push_back(it->second);
      }
      model.triangleMaterial.push_back(mesh.material_ids.empty() ? -1 : mesh.material_ids[f]);
      offset += fv;
    }
  }
  return model;
}

}  // namespace tessera
