// The radiosity solution of the Cornell box, viewed through the standard camera, against an
// independent reference: Blender Cycles' path-traced image (scenes/cornell-box/reference). Every
// surface is Lambertian, so the converged radiosity solution is the whole answer and only the
// patch discretisation separates it from the path tracer; a wrong unit (E = pi Ke), a lost
// cosine or a lost bounce would show as an error far above the bound.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/radiosity_lookup.h"
#include "renderer/radiosity/radiosity_solve.h"

namespace tessera::radiosity::testing {
namespace {

const std::filesystem::path kSceneDir = "/work/shared/scenes/cornell-box";

// The OBJ has only v and f lines per object, with usemtl; enough to read it here without a loader.
std::vector<RadiositySurface> readCornellBox() {
  std::ifstream in(kSceneDir / "cornell_box.obj");
  std::vector<Imath::V3f> positions;
  std::vector<RadiositySurface> surfaces;
  const std::map<std::string, std::pair<Imath::C3f, Imath::C3f>> materials = {
      {"white", {Imath::C3f(0.725f, 0.71f, 0.68f), Imath::C3f(0.0f)}},
      {"red", {Imath::C3f(0.63f, 0.065f, 0.05f), Imath::C3f(0.0f)}},
      {"green", {Imath::C3f(0.14f, 0.45f, 0.091f), Imath::C3f(0.0f)}},
      {"light", {Imath::C3f(0.0f), Imath::C3f(17.0f, 12.0f, 4.0f) * std::numbers::pi_v<float>}}};
  std::map<int, uint32_t> local;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v") {
      Imath::V3f p;
      words >> p.x >> p.y >> p.z;
      positions.push_back(p);
    } else if (tag == "o") {
      surfaces.emplace_back();
      words >> surfaces.back().name;
      local.clear();
    } else if (tag == "usemtl") {
      std::string name;
      words >> name;
      surfaces.back().reflectivity = materials.at(name).first;
      surfaces.back().emission = materials.at(name).second;
    } else if (tag == "f") {
      std::vector<uint32_t> face;
      std::string corner;
      while (words >> corner) {
        const int global = std::stoi(corner.substr(0, corner.find('/'))) - 1;
        auto [it, fresh] = local.try_emplace(global, surfaces.back().positions.size());
        if (fresh) surfaces.back().positions.push_back(positions.at(global));
        face.push_back(it->second);
      }
      for (size_t k = 1; k + 1 < face.size(); ++k)
        surfaces.back().triangles.push_back({face[0], face[k], face[k + 1]});
    }
  }
  return surfaces;
}

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;
};

Image readReference() {
  Imf::InputFile file((kSceneDir / "reference/cycles_ref_128.exr").c_str());
  const Imath::Box2i window = file.header().dataWindow();
  Image image;
  image.width = window.max.x - window.min.x + 1;
  image.height = window.max.y - window.min.y + 1;
  image.rgb.assign(static_cast<size_t>(image.width) * image.height * 3, 0.0f);
  Imf::FrameBuffer frame;
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    char* base = reinterpret_cast<char*>(image.rgb.data() + c) -
                 (window.min.x + window.min.y * image.width) * 3 * sizeof(float);
    frame.insert(names[c],
                 Imf::Slice(Imf::FLOAT, base, 3 * sizeof(float), 3 * sizeof(float) * image.width));
  }
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  return image;
}

// The standard view with a 4 x 4 grid of samples per pixel (the reference's box filter).
Image renderRadiosity(const PatchMesh& mesh, const RadiositySolution& solution, int size) {
  const PatchScene scene(mesh);
  const Imath::V3f eye(278, 273, -800), forward(0, 0, 1), up(0, 1, 0);
  const Imath::V3f right = forward.cross(up);  // world -x, as the reference's look-at
  const float tanHalf = std::tan(0.5f * 39.3077f * std::numbers::pi_v<float> / 180.0f);
  Image image{size, size, std::vector<float>(static_cast<size_t>(size) * size * 3, 0.0f)};
  const int grid = 4;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      Imath::V3f sum(0.0f);
      for (int sy = 0; sy < grid; ++sy) {
        for (int sx = 0; sx < grid; ++sx) {
          const float px = (x + (sx + 0.5f) / grid) / size * 2.0f - 1.0f;
          const float py = 1.0f - (y + (sy + 0.5f) / grid) / size * 2.0f;
          const Imath::V3f dir = forward + right * (px * tanHalf) + up * (py * tanHalf);
          const int patch = scene.firstHit(eye, dir, 0.0f);
          if (patch < 0) continue;
          const Patch& p = mesh.patches[patch];
          const float t = (p.centre - eye).dot(p.normal) / dir.dot(p.normal);
          const Imath::V3d hit(eye + dir * t);
          const Imath::V3d a(mesh.vertexPositions[p.vertices[0]]);
          const Imath::V3d e1 = Imath::V3d(mesh.vertexPositions[p.vertices[1]]) - a;
          const Imath::V3d e2 = Imath::V3d(mesh.vertexPositions[p.vertices[2]]) - a;
          const Imath::V3d d = hit - a;
          const double aa = e1.dot(e1), ab = e1.dot(e2), bb = e2.dot(e2);
          const double det = aa * bb - ab * ab;
          const double w1 = (bb * d.dot(e1) - ab * d.dot(e2)) / det;
          const double w2 = (aa * d.dot(e2) - ab * d.dot(e1)) / det;
          const Imath::C3f b =
              lookupPatch(solution, patch, static_cast<float>(w1), static_cast<float>(w2))
                  .radiosity;
          sum += Imath::V3f(b.x, b.y, b.z) / std::numbers::pi_v<float>;
        }
      }
      for (int c = 0; c < 3; ++c)
        image.rgb[(static_cast<size_t>(y) * size + x) * 3 + c] = sum[c] / (grid * grid);
    }
  }
  return image;
}

// The reference README's measure: mean of (test - ref)^2 / (ref^2 + 0.01) over the pixels whose
// reference channels are all below 1.5 (the light panel's edges depend on the pixel filter).
double relativeMse(const Image& test, const Image& ref) {
  double sum = 0.0;
  size_t count = 0;
  for (size_t p = 0; p < ref.rgb.size() / 3; ++p) {
    if (ref.rgb[3 * p] >= 1.5f || ref.rgb[3 * p + 1] >= 1.5f || ref.rgb[3 * p + 2] >= 1.5f)
      continue;
    for (int c = 0; c < 3; ++c) {
      const double r = ref.rgb[3 * p + c], d = test.rgb[3 * p + c] - r;
      sum += d * d / (r * r + 0.01);
      ++count;
    }
  }
  return sum / count;
}

TEST(CornellReference, RadiosityViewMatchesCycles) {
  if (!std::filesystem::exists(kSceneDir / "reference/cycles_ref_128.exr"))
    GTEST_SKIP() << "no reference image at " << kSceneDir;
  const auto box = readCornellBox();
  ASSERT_EQ(box.size(), 8u);
  const Image ref = readReference();
  ASSERT_EQ(ref.width, 128);
  auto errorAt = [&](const std::vector<RadiositySurface>& surfaces, double patchSize) {
    RadiositySettings s;
    s.patchSize = patchSize;
    s.hemicubeResolution = 32;
    s.hemicubeOrigins = 2;
    s.shootingThreshold = 1e-2;
    const RadiositySolution solution = solveRadiosity(surfaces, s);
    const PatchMesh mesh = buildPatchMesh(surfaces, s.patchSize, s.maxPatches);
    std::printf("patch size %g mm: %zu patches\n", patchSize, mesh.patches.size());
    return relativeMse(renderRadiosity(mesh, solution, ref.width), ref);
  };
  // Measured: 0.0036 at patch size 160 mm, 0.0012 at 80 mm (more in docs/PERFORMANCE.md): the
  // error is discretisation and falls to a third when the patch size halves; a systematic error
  // would not fall.
  const double coarse = errorAt(box, 160.0), fine = errorAt(box, 80.0);
  std::printf("relative MSE against Cycles: %.3g (patch 160 mm), %.3g (patch 80 mm)\n", coarse,
              fine);
  EXPECT_LT(fine, 0.5 * coarse);
  EXPECT_LT(fine, 0.002);
  // The measure sees a units mistake: emission as radiance instead of exitance (E = Ke).
  auto wrongUnits = box;
  for (auto& surface : wrongUnits) surface.emission /= std::numbers::pi_v<float>;
  EXPECT_GT(errorAt(wrongUnits, 160.0), 0.08);  // measured 0.11
}

}  // namespace
}  // namespace tessera::radiosity::testing
