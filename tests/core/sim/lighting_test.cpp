// Lighting: the lux scale, the lamp/window split, the window gradient, cast shadows and shading.
// Uses the simulator's internal World so irradiance can be read off white textures.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/desk_scene.h"
#include "sim/internal.h"

namespace rovis::sim {
namespace {

using detail::Face;
using detail::World;

const Face& deskTop(const World& w) {
  for (const Face& f : w.faces)
    if (f.owner == detail::kOwnerDesk && f.receiver) return f;
  throw std::runtime_error("no desk top");
}

// Bakes with every albedo set to 1, so lit values are E * exposure.
World bakeWhite(const Scene& s, const Illumination& light, const CameraSettings& cs) {
  World w = detail::buildWorld(s);
  for (Face& f : w.faces) f.albedo.setTo(cv::Scalar::all(1.0));
  detail::bakeLighting(w, s, light, cs);
  return w;
}

double toLux(double v, const CameraSettings& cs) {
  return v / (cs.white_level / (0.85 * cs.reference_lux));
}

// Lit value of the face at a world point (nearest texel).
double litAt(const Face& f, const cv::Vec3d& X) {
  const cv::Vec3d r = X - f.origin;
  const int a = static_cast<int>(r.dot(f.u) / f.u.dot(f.u) * f.lit.cols);
  const int b = static_cast<int>(r.dot(f.v) / f.v.dot(f.v) * f.lit.rows);
  return f.lit.at<cv::Vec3f>(b, a)[1];
}

TEST(SimLighting, MeanDeskIlluminanceIsTheLuxValue) {
  const Scene empty;  // desk, marker, room; nothing casts a shadow on the desk top
  CameraSettings cs;
  for (double f : {0.0, 0.4, 1.0}) {
    Illumination light;
    light.lux = 300;
    light.daylight_fraction = f;
    const World w = bakeWhite(empty, light, cs);
    const Face& top = deskTop(w);
    const double mean = toLux(cv::mean(top.lit)[1], cs);
    EXPECT_NEAR(mean, 300.0, 3.0) << "daylight fraction " << f;
  }
}

TEST(SimLighting, WindowSideIsBrighterInDaylight) {
  const Scene empty;
  CameraSettings cs;
  Illumination light;
  light.daylight_fraction = 1.0;
  light.window_gradient = 0.6;
  const World w = bakeWhite(empty, light, cs);
  const Face& top = deskTop(w);
  // Columns run from the window side (+Y) to the far side.
  const double near_window = cv::mean(top.lit.colRange(0, top.lit.cols / 10))[1];
  const double far_side = cv::mean(top.lit.colRange(top.lit.cols * 9 / 10, top.lit.cols))[1];
  EXPECT_NEAR(near_window / far_side, 1.27 / 0.73, 0.05);
  // The lamp alone (2.2 m up, cos / d^2) is brightest under it, at the desk centre.
  light.daylight_fraction = 0;
  const World l = bakeWhite(empty, light, cs);
  const Face& lt = deskTop(l);
  const double centre = litAt(lt, {0.7, 0.0, 0.0}), corner = litAt(lt, {0.42, 0.43, 0.0});
  EXPECT_GT(centre, 1.03 * corner);
}

TEST(SimLighting, ObjectsCastShadowsAndSidesAreDarker) {
  Scene s;
  DeskObject mug;
  mug.kind = ObjectKind::kMug;
  mug.centre = {0.7, 0.0};
  mug.yaw_deg = 0;  // handle to +X
  mug.length_m = mug.width_m = 0.08;
  mug.height_m = 0.095;
  s.objects.push_back(mug);
  DeskObject book;
  book.kind = ObjectKind::kBook;
  book.centre = {0.55, -0.25};
  book.length_m = 0.25;
  book.width_m = 0.18;
  book.height_m = 0.05;
  s.objects.push_back(book);
  CameraSettings cs;
  Illumination light;
  light.daylight_fraction = 1.0;  // light from +Y and above: shadows fall towards -Y
  const World w = bakeWhite(s, light, cs);
  const Face& top = deskTop(w);
  const double shadow_side = litAt(top, {0.7, -0.08, 0.0});
  const double lit_side = litAt(top, {0.7, 0.08, 0.0});
  EXPECT_LT(shadow_side, 0.75 * lit_side);
  EXPECT_GT(shadow_side, 0.2 * lit_side) << "the diffuse share stays";
  // Lamp only: the book's top is lit more than its sides.
  light.daylight_fraction = 0;
  const World l = bakeWhite(s, light, cs);
  const int top_face = l.top_face[1];
  const double top_e = cv::mean(l.faces[top_face].lit)[1];
  for (int k = 1; k <= 4; ++k) EXPECT_LT(cv::mean(l.faces[top_face + k].lit)[1], 0.6 * top_e) << k;
  // Around the mug's foot the desk is darker (lamp shadow and contact darkening).
  const Face& lt = deskTop(l);
  EXPECT_LT(litAt(lt, {0.7 - 0.043, 0.0, 0.0}), litAt(lt, {0.7 - 0.2, 0.0, 0.0}));
}

}  // namespace
}  // namespace rovis::sim
