// Image textures from OBJ/MTL and from the scene's Material fields, through the renderer, with
// the radiosity's mean albedo and clear errors for missing files.
#include "renderer/prepared_frame.h"
// (the proto-including header first; see surface_scenes.h)

#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"
#include "tests/surface/surface_scenes.h"

namespace tessera {
namespace {
using namespace tessera::testing;
using namespace tessera::surface_testing;

// A unit quad facing -z (towards a camera on -z) with vt (0,0)..(1,1), using MTL material
// `paint` with `mtlBody`.
void writeQuadObj(const TempDirectory& dir, const std::string& mtlBody) {
  writeText(dir / "quad.mtl", "newmtl paint\n" + mtlBody);
  writeText(dir / "quad.obj",
            "mtllib quad.mtl\n"
            "v 1 -1 0\nv -1 -1 0\nv -1 1 0\nv 1 1 0\n"
            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
            "usemtl paint\n"
            "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
}

// Left half of the image red, right half green: 8-bit sRGB, so 255 decodes to exactly 1.
void writeRedGreen(const std::filesystem::path& file) {
  writeRgbImage(
      file, 64, 64,
      [](int x, int, float* c) {
        c[0] = x < 32 ? 1.0f : 0.0f;
        c[1] = x < 32 ? 0.0f : 1.0f;
        c[2] = 0.0f;
      },
      OIIO::TypeDesc::UINT8);
}

// A camera on -z looking at the quad, filling the frame; lit only by a constant environment
// of radiance 1. A flat diffuse surface in free space then has radiance exactly its albedo
// (path tracing: every cosine-sampled bounce escapes to the environment).
v1::Scene sceneFor(const std::string& objFile) {
  v1::Scene s;
  setCamera(s, vec(0, 0, -3), vec(0, 0, 0), 32, 32, 30);
  auto* o = s.add_objects();
  o->set_name("quad");
  o->mutable_mesh()->set_path(objFile);
  *s.mutable_environment()->mutable_color() = rgb(1, 1, 1);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  s.mutable_render()->set_samples_per_pixel(4);
  s.mutable_render()->set_max_depth(4);
  return s;
}

TEST(TexturedObj, RendersWithTheTexturesColours) {
  TempDirectory dir;
  writeRedGreen(dir / "redgreen.png");
  writeQuadObj(dir, "Kd 1 1 1\nmap_Kd redgreen.png\n");
  PreparedFrame frame(sceneFor("quad.obj"), dir.path(), 0);
  ImageBuffer img = renderFrame(frame, 16);
  // Seen from -z the image's s runs with the camera's right (vt u along -x = image right).
  const double kd = 0.999;  // MTL reflectivities are clamped below 1
  RegionStats leftR = regionStats(img, 0, 2, 2, 14, 30), leftG = regionStats(img, 1, 2, 2, 14, 30);
  RegionStats rightR = regionStats(img, 0, 18, 2, 30, 30),
              rightG = regionStats(img, 1, 18, 2, 30, 30);
  EXPECT_NEAR(leftR.mean, kd, 1e-3);
  EXPECT_NEAR(leftG.mean, 0.0, 1e-3);
  EXPECT_NEAR(rightR.mean, 0.0, 1e-3);
  EXPECT_NEAR(rightG.mean, kd, 1e-3);
  EXPECT_NEAR(regionStats(img, 2, 0, 0, 32, 32).mean, 0.0, 1e-6);
}

TEST(TexturedObj, RadiosityReflectivityIsTheTexturesMeanTimesKd) {
  TempDirectory dir;
  writeRedGreen(dir / "redgreen.png");
  writeQuadObj(dir, "Kd 0.5 0.8 0.6\nmap_Kd redgreen.png\n");
  PreparedFrame frame(sceneFor("quad.obj"), dir.path(), 0);
  int material = frame.objects()[0].mesh.triangleMaterial[0];
  Color rho = frame.radiosityReflectivity(material);
  EXPECT_NEAR(rho.x, 0.5 * 0.5, 1e-3);
  EXPECT_NEAR(rho.y, 0.5 * 0.8, 1e-3);
  EXPECT_NEAR(rho.z, 0.0, 1e-6);
  // Untextured materials report their own Kd.
  EXPECT_EQ(frame.radiosityReflectivity(0), frame.materials()[0].diffuse);
}

TEST(TexturedObj, SceneMaterialMapKdWithAPlanarMappingTiles) {
  // The same texture from the scene's Material fields, projected with a planar mapping at
  // two repeats across the quad: four alternating red/green columns.
  TempDirectory dir;
  writeRedGreen(dir / "redgreen.png");
  writeQuadObj(dir, "Kd 1 1 1\n");
  v1::Scene s = sceneFor("quad.obj");
  auto* m = s.add_materials();
  m->set_name("projected");
  *m->mutable_diffuse() = rgb(0.9, 0.9, 0.9);
  m->set_map_kd("redgreen.png");
  auto* mapping = m->mutable_mapping();
  mapping->set_kind(v1::TextureMapping::MAPPING_PLANAR);
  *mapping->mutable_axis() = vec(0, 0, -1);
  *mapping->mutable_reference() = vec(1, 0, 0);
  *mapping->mutable_origin() = vec(-1, -1, 0);
  s.mutable_objects(0)->set_material("projected");
  PreparedFrame frame(s, dir.path(), 0);
  ImageBuffer img = renderFrame(frame, 16);
  // The quad spans 2 units, so u from 0 to 2 across it: columns change every quarter.
  int changes = 0;
  bool wasRed = img.at(1, 16, 0) > img.at(1, 16, 1);
  for (int x = 1; x < 31; ++x) {
    bool red = img.at(x, 16, 0) > img.at(x, 16, 1);
    if (red != wasRed) ++changes;
    wasRed = red;
  }
  EXPECT_EQ(changes, 3);
}

TEST(MissingTexture, SceneMaterialErrorNamesTheFileAndTheMaterial) {
  TempDirectory dir;
  writeQuadObj(dir, "Kd 1 1 1\n");
  writeText(dir / "scene.txtpb", R"(
    camera { position { z: -3 } look_at { z: 0 } fov_degrees: 30 width: 8 height: 8 }
    materials { name: "brick" diffuse { r: 0.5 g: 0.5 b: 0.5 } map_kd: "textures/brick.png" }
    objects { name: "wall" mesh { path: "quad.obj" } material: "brick" }
  )");
  v1::Scene s = loadSceneFile(dir / "scene.txtpb");
  try {
    PreparedFrame frame(s, dir.path(), 0);
    FAIL() << "a missing map_kd must be refused";
  } catch (const SceneError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("brick.png"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'brick'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("map_kd"), std::string::npos) << msg;
  }
}

TEST(MissingTexture, MtlErrorNamesTheFileTheObjAndTheMaterial) {
  TempDirectory dir;
  writeQuadObj(dir, "Kd 1 1 1\nbump lost_height.png\n");
  v1::Scene s = sceneFor("quad.obj");
  try {
    PreparedFrame frame(s, dir.path(), 0);
    FAIL() << "a missing bump map must be refused";
  } catch (const SceneError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("lost_height.png"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'paint'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("quad.obj"), std::string::npos) << msg;
  }
}

TEST(MissingTexture, UnreadableTextureAndMissingEnvironmentAreRefused) {
  TempDirectory dir;
  writeText(dir / "notanimage.png", "this is text, not a PNG");
  writeQuadObj(dir, "Kd 1 1 1\nmap_Kd notanimage.png\n");
  try {
    PreparedFrame frame(sceneFor("quad.obj"), dir.path(), 0);
    FAIL() << "an unreadable map_Kd must be refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("notanimage.png"), std::string::npos) << e.what();
  }
  writeQuadObj(dir, "Kd 1 1 1\n");
  v1::Scene s = sceneFor("quad.obj");
  s.mutable_environment()->set_map("sky/missing.hdr");
  try {
    PreparedFrame frame(s, dir.path(), 0);
    FAIL() << "a missing environment map must be refused";
  } catch (const SceneError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("missing.hdr"), std::string::npos) << msg;
    EXPECT_NE(msg.find("environment"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace tessera
