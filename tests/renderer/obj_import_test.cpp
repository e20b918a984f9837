// OBJ/MTL import: the Cornell box's materials and emitters, CRLF files, and clear errors.
#include "renderer/obj_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "renderer/lights.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

fs::path cornellDir() {
  return fs::path(TESSERA_SOURCE_DIR) / "scenes/cornell-box";
}

TEST(ObjImport, CornellBoxMaterialsAndEmissionComeFromTheMtl) {
  ObjModel m = importObj(cornellDir() / "cornell_box.obj");
  EXPECT_EQ(m.indices.size() / 3, m.triangleMaterial.size());
  EXPECT_EQ(m.triangleMaterial.size(), 38u);  // 19 quads
  bool light = false;
  for (const auto& mat : m.materials)
    if (mat.name() == "light") {
      light = true;
      EXPECT_DOUBLE_EQ(mat.emission().r(), 17);
      EXPECT_DOUBLE_EQ(mat.emission().g(), 12);
      EXPECT_DOUBLE_EQ(mat.emission().b(), 4);
    } else if (mat.name() == "red") {
      EXPECT_NEAR(mat.diffuse().r(), 0.63, 1e-6);
    }
  EXPECT_TRUE(light);
  // Emissive triangles become area lights facing down into the room (the panel's two
  // triangles, one quad, one light).
  v1::Scene s = loadSceneFile(cornellDir() / "cornell_box.txtpb");
  PreparedFrame f(s, cornellDir(), 0);
  EXPECT_EQ(f.lights().size(), 1u);
  EXPECT_EQ(f.plan().areaLights, 1);  // the plan counts them as the renderer makes them
  auto ls = f.lights()[0]->sample(Imath::V3f(278, 0, 278), Imath::V3f(0, 1, 0), 0.5f,
                                  Imath::V2f(0.5f, 0.5f));
  ASSERT_TRUE(ls);
  EXPECT_GT(ls->wi.y, 0.9f);
  EXPECT_GT(ls->contribution.x, 0);
}

TEST(ObjImport, CrlfLineEndingsImportTheSameModel) {
  fs::path dir = fs::temp_directory_path() / ("tessera_crlf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"cornell_box.obj", "cornell_box.mtl"}) {
    std::ifstream in(cornellDir() / name);
    std::ostringstream out;
    std::string line;
    while (std::getline(in, line)) out << line << "\r\n";
    std::ofstream(dir / name, std::ios::binary) << out.str();
  }
  ObjModel a = importObj(cornellDir() / "cornell_box.obj");
  ObjModel b = importObj(dir / "cornell_box.obj");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.indices, b.indices);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name(), b.materials[i].name());
    EXPECT_EQ(a.materials[i].SerializeAsString(), b.materials[i].SerializeAsString());
  }
  fs::remove_all(dir);
}

TEST(ObjImport, MissingFileAndBadFaceIndexAreClearErrors) {
  try {
    importObj("/nonexistent/box.obj");
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/box.obj: no such OBJ file"),
              std::string::npos);
  }
  fs::path dir = fs::temp_directory_path() / ("tessera_badobj_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
  try {
    importObj(dir / "bad.obj");
    ADD_FAILURE() << "a face index beyond the vertices was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Found by tests/fuzz/fuzz_obj_mtl: tinyobjloader checks neither normal nor texture indices, and
// the import read past the end of its lists.
TEST(ObjImport, NormalAndTextureIndicesBeyondTheirListsAreClearErrors) {
  fs::path dir = fs::temp_directory_path() / ("tessera_badidx_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "uv.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/3\n";
  std::ofstream(dir / "n.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//7\n";
  for (const auto& [file, what] :
       {std::pair{"uv.obj", "texture coordinate 3 of 1"}, std::pair{"n.obj", "normal 7 of 1"}}) {
    try {
      importObj(dir / file);
      ADD_FAILURE() << file << ": an index beyond its list was accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(ObjImport, MtlIllumModesMapToMirrorAndGlass) {
  const float kd[3] = {0.5f, 0.5f, 0.5f}, ks[3] = {1, 1, 1}, tf[3] = {1, 1, 1}, ke[3] = {0, 0, 0};
  v1::Material mirror = materialFromMtl("m", kd, ks, tf, ke, 10, 1, 1, 3);
  EXPECT_TRUE(mirror.mirror());
  EXPECT_DOUBLE_EQ(mirror.transmission().r(), 0);
  v1::Material glass = materialFromMtl("g", kd, ks, tf, ke, 10, 1.5f, 1, 7);
  EXPECT_DOUBLE_EQ(glass.transmission().r(), 1);
  EXPECT_DOUBLE_EQ(glass.ior(), 1.5);
  v1::Material faded = materialFromMtl("d", kd, ks, tf, ke, 10, 1, 0.25f, 2);
  EXPECT_NEAR(faded.transmission().r(), 0.75, 1e-6);
}

TEST(ObjImport, TheCornellLightPanelIsOneLightThatLightsAsMuchAsItsTwoTriangles) {
  // The Cornell box's light panel is one light now; its irradiance on the floor is the sum of
  // what its two triangles gave (quadrature over each triangle as the reference).
  v1::Scene s = loadSceneFile(cornellDir() / "cornell_box.txtpb");
  PreparedFrame frame(s, cornellDir(), 0);
  ASSERT_EQ(frame.lights().size(), 1u);
  const auto* light = dynamic_cast<const AreaLight*>(frame.lights()[0].get());
  ASSERT_NE(light, nullptr);
  const PlanarShape& q = light->shape();
  for (const Vec3& p : {Vec3(278, 0, 278), Vec3(50, 0, 500), Vec3(500, 300, 100)}) {
    const Vec3 n = p.y > 0 ? Vec3(-1, 0, 0) : Vec3(0, 1, 0);
    double estimate = 0;
    const int g = 64;
    for (int i = 0; i < g * g; ++i) {
      auto ls = light->sample(p, n, (i + 0.5f) / (g * g),
                              Vec2(((i * 7) % g + 0.5f) / g, ((i * 13) % g + 0.5f) / g));
      if (ls) estimate += ls->contribution.x * std::max(0.0f, ls->wi.dot(n));
    }
    estimate /= g * g;
    double reference = 0;
    const int k = 200;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        const Vec3 x = q.a + q.b * ((i + 0.5f) / k) + q.c * ((j + 0.5f) / k);
        const Vec3 d = x - p;
        const float r2 = d.length2();
        const Vec3 w = d / std::sqrt(r2);
        reference += std::max(0.0f, w.dot(n)) * std::max(0.0f, -w.dot(q.normal)) / r2;
      }
    reference *= 17.0 * q.area / (k * k);  // the panel's red radiance
    EXPECT_NEAR(estimate, reference, 0.01 * reference) << p.x << " " << p.y << " " << p.z;
  }
}

}  // namespace
}  // namespace tessera
