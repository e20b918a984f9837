// Thin lens: a point off the plane of focus images as a disk whose radius follows the
// thin-lens formula, r = R |1/z_f - 1/z| in units of tan(angle).
#include <gtest/gtest.h>

#include "renderer/prepared_frame.h"
#include "renderer/tile_renderer.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

TEST(ThinLens, BlurCircleMatchesTheThinLensFormula) {
  for (double z : {2.5, 10.0}) {
    v1::Scene s;
    const int res = 200;
    setCamera(s, vec(0, 0, 0), vec(0, 0, 1), res, res, 20);
    auto* lens = s.mutable_camera()->mutable_lens();
    const double R = 0.1, zf = 5.0, rs = 0.01;
    lens->set_aperture_radius(R);
    lens->set_focus_distance(zf);
    auto* m = s.add_materials();
    m->set_name("glow");
    *m->mutable_emission() = rgb(1, 1, 1);
    addSphere(s, "glow", vec(0, 0, z), rs);
    s.mutable_render()->set_samples_per_pixel(256);
    PreparedFrame frame(s, ".", 0);
    const double ppt = frame.camera().pixelsPerTan();
    const double expected = R * std::fabs(1 / zf - 1 / z) * ppt;  // pixels
    const int half = static_cast<int>(expected) + 6;
    PixelRect rect{res / 2 - half, res / 2 - half, res / 2 + half, res / 2 + half};
    ImageBuffer img = renderRect(frame, rect);
    // Second moment about the centre: a uniform disk of radius r has <d^2> = r^2 / 2; the
    // sphere's own image (radius rs/z) and the pixel box (1/6 px^2) add theirs.
    double w = 0, wx = 0, wy = 0, wr2 = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        double v = img.at(x, y, 0);
        double px = rect.x0 + x + 0.5 - res / 2.0, py = rect.y0 + y + 0.5 - res / 2.0;
        w += v;
        wx += v * px;
        wy += v * py;
        wr2 += v * (px * px + py * py);
      }
    ASSERT_GT(w, 0);
    double cx = wx / w, cy = wy / w;
    double m2 = wr2 / w - cx * cx - cy * cy;
    double sphereImage = rs / z * ppt;
    double measured = std::sqrt(2 * (m2 - sphereImage * sphereImage / 2 - 1.0 / 6));
    EXPECT_NEAR(measured, expected, 0.05 * expected) << "point at z = " << z;
    EXPECT_NEAR(cx, 0, 0.5);
    EXPECT_NEAR(cy, 0, 0.5);
  }
}

TEST(ThinLens, ApertureZeroIsAPinholeWithNoLensSamples) {
  v1::Scene s;
  setCamera(s, vec(0, 0, 0), vec(0, 0, 1), 8, 8, 40);
  s.mutable_camera()->mutable_lens()->set_aperture_radius(0);
  addDiffuse(s, "white", 0.5);
  addSphere(s, "white", vec(0, 0, 3), 1);
  PreparedFrame frame(s, ".", 0);
  EXPECT_FALSE(frame.camera().hasLens());
  EXPECT_FALSE(frame.plan().lensSampling);
  Ray a = frame.camera().generateRay(4, 4, Vec2(0.1f, 0.9f), 0);
  Ray b = frame.camera().generateRay(4, 4, Vec2(0.9f, 0.1f), 0);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.direction, b.direction);
}

}  // namespace
}  // namespace tessera
