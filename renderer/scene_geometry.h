#pragma once
// The build stage's geometry: the frame's materials (the scene's, then each OBJ's), its objects
// in world space (or object space with transform steps when they move within the shutter), with
// degenerate triangles dropped. OBJ files are read once per process and shared between frames.
#include <Imath/ImathMatrix.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "renderer/materials.h"
#include "renderer/util/math.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

struct ObjModel;

// Every material of the frame, index 0 the default grey. `sources` and `owners` keep the
// proto fields (texture paths rebased onto the asset root) and a name for messages.
struct MaterialTable {
  std::vector<Material> materials;
  std::vector<std::string> names;  // "" for the default and for lights' emitters
  std::vector<v1::Material> sources;
  std::vector<std::string> owners;  // "materials[2] ('brick')"
  int indexOf(const std::string& name) const;
};

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // empty or one per position
  std::vector<Vec2> uvs;      // empty or one per position
  std::vector<uint32_t> indices;
  std::vector<int> triangleMaterial;
  // Per triangle, its unit geometric normal on the side of its vertex normals (the author's
  // front), filled by buildFrame (orientedFaceNormals) so that a hit only reads it.
  std::vector<Vec3> faceNormals;
};

// Each triangle's unit geometric normal (b - a) x (c - a), turned to the side its vertex
// normals point to on average when the mesh has them.
std::vector<Vec3> orientedFaceNormals(const Mesh& mesh);

struct SceneObject {
  enum class Kind { kMesh, kSphere, kDisk } kind = Kind::kMesh;
  std::string name;
  Mesh mesh;             // world space when static, object space when moving
  Vec3 centre{0, 0, 0};  // sphere/disk
  Vec3 normal{0, 0, 1};  // disk
  float radius = 0;      // sphere/disk
  int material = 0;      // sphere/disk
  bool moving = false;
  bool emittersSampled = false;    // its emissive triangles are lights
  std::vector<Imath::M44f> steps;  // object-to-world at evenly spaced shutter times
  Imath::M44f worldToObject;       // inverse of steps[0], for object-space textures
};

struct SceneGeometry {
  MaterialTable materials;
  std::vector<std::filesystem::path> files;  // the OBJ and MTL files read, in order
  std::vector<SceneObject> objects;          // the scene's objects, in order (lights append theirs)
  float sceneRadius = 1;
  std::vector<std::string> warnings;
};

// Materials and objects of `scene` over the shutter [shutterOpen, shutterClose]; mesh paths
// resolve beneath `assetRoot`. Throws SceneError naming the field.
SceneGeometry buildSceneGeometry(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                                 double shutterOpen, double shutterClose);

// An OBJ file read once per process (again when its modification time changes), its MTL
// libraries confined beneath `assetRoot` (importObj).
std::shared_ptr<const ObjModel> loadObjCached(const std::filesystem::path& file,
                                              const std::filesystem::path& assetRoot);

// The object's transform at `time` in [0, 1] of the shutter: the same linear blend of
// neighbouring steps that Embree applies to a moving instance.
Imath::M44f objectToWorldAt(const SceneObject& object, float time);

inline Vec3 transformPoint(const Imath::M44f& m, const Vec3& p) {
  Vec3 out;
  m.multVecMatrix(p, out);
  return out;
}
// Normals transform by the inverse transpose: callers pass the inverse (world-to-object), which
// they compute once per object or per hit rather than once per normal.
inline Vec3 transformNormal(const Imath::M44f& inv, const Vec3& n) {
  Vec3 out(inv[0][0] * n.x + inv[0][1] * n.y + inv[0][2] * n.z,
           inv[1][0] * n.x + inv[1][1] * n.y + inv[1][2] * n.z,
           inv[2][0] * n.x + inv[2][1] * n.y + inv[2][2] * n.z);
  return normalizedSafe(out, n);
}

}  // namespace tessera
