#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "camera/rectification.h"
#include "common/error.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"
#include "stereo/height_map.h"
#include "../../support/desk_scenes.h"
#include "../../support/synthetic.h"

namespace rovis::stereo {
namespace {

// The simulated desk top is the plane Z = 0 (world = robot base, Z up).
const Plane kDesk{cv::Vec3d(0, 0, 1), 0.0};

// Points on a grid over the middle of a quad (the fraction `inner` of it).
std::vector<cv::Point2d> innerGrid(const Quad& q, double inner, int n = 5) {
  std::vector<cv::Point2d> pts;
  const double a = 0.5 - inner / 2;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = a + inner * i / (n - 1), v = a + inner * j / (n - 1);
      pts.push_back((q[0] * (1 - u) + q[1] * u) * (1 - v) + (q[3] * (1 - u) + q[2] * u) * v);
    }
  return pts;
}

double median(std::vector<float> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](float x) { return x != x; }), v.end());
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(HeightMap, MeasuresTheDeskAndTheTopsOfTheBooksOnIt) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  int books = 0;
  for (int seed : {1, 2, 3, 4, 5, 100}) {
    const sim::StereoRender r = test::renderDesk(seed);
    const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
    const HeightMap map(gl, gr, calib, kDesk, cv::Rect(0, 0, gl.cols, gl.rows), HeightMapOptions());
    EXPECT_GT(map.matchedFraction(), 0.3) << "scene " << seed;
    const Quad marker{r.truth.marker_left[0], r.truth.marker_left[1], r.truth.marker_left[2],
                      r.truth.marker_left[3]};
    EXPECT_LT(std::abs(median(map.heightsAt(innerGrid(marker, 0.6)))), 0.004) << "scene " << seed;
    for (const sim::BookTruth& b : r.truth.books) {
      if (b.occluded_left > 0.02 || b.in_image_left < 1) continue;
      double top = 0;
      for (const cv::Vec3d& X : b.corners_world) top += X[2] / 4;
      EXPECT_NEAR(median(map.heightsAt(innerGrid(b.corners_left, 0.5))), top, 0.004)
          << "scene " << seed << " book " << b.id;
      ++books;
    }
  }
  EXPECT_GE(books, 7);
}

TEST(HeightMap, MeasuresThroughDistortingLenses) {
  // Barrel distortion in both lenses: the pair is rectified from the delivered (distorted)
  // images through the lens model and queried at delivered pixels.
  sim::RigOptions rig;
  rig.k1 = -0.12;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  ASSERT_TRUE(calib.distortsLeft());
  int books = 0;
  for (int seed : {1, 2, 3, 4, 5}) {
    const sim::StereoRender r = test::renderDesk(seed, true, 500, rig);
    const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
    const HeightMap map(gl, gr, calib, kDesk, cv::Rect(0, 0, gl.cols, gl.rows), HeightMapOptions());
    for (const sim::BookTruth& b : r.truth.books) {
      if (b.occluded_left > 0.02 || b.in_image_left < 1) continue;
      double top = 0;
      for (const cv::Vec3d& X : b.corners_world) top += X[2] / 4;
      // The top up to 10 % from its border: most of it at the top's height.
      int level = 0, seen = 0;
      for (const float h : map.heightsAt(innerGrid(b.corners_left, 0.8, 9))) {
        if (h != h) continue;
        ++seen;
        level += std::abs(h - top) < 0.006;
      }
      EXPECT_GT(level, 0.8 * seen) << "scene " << seed << " book " << b.id;
      ++books;
    }
  }
  EXPECT_GE(books, 6);
}

TEST(HeightMap, MatchesOnlyTheRegionAskedFor) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(1);
  const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
  const sim::BookTruth& b = r.truth.books[0];
  std::vector<cv::Point2f> c(b.corners_left.begin(), b.corners_left.end());
  const cv::Rect box = cv::boundingRect(c);
  const HeightMap map(gl, gr, calib, kDesk, box, HeightMapOptions());
  double top = 0;
  for (const cv::Vec3d& X : b.corners_world) top += X[2] / 4;
  EXPECT_NEAR(median(map.heightsAt(innerGrid(b.corners_left, 0.5))), top, 0.004);
  // Far outside the region (the rectified box around it is grown by a few pixels only).
  const std::vector<float> far = map.heightsAt({cv::Point2d(box.x - 60, box.y - 60),
                                                cv::Point2d(box.br().x + 60, box.br().y + 60)});
  EXPECT_TRUE(far[0] != far[0] && far[1] != far[1]);
  // The 5 px window plus 2 at 512 of 1024 px: 8 delivered pixels; at full width 4.
  EXPECT_DOUBLE_EQ(map.windowReachPx(), 8.0);
  HeightMapOptions full;
  full.working_width_px = 1024;
  EXPECT_DOUBLE_EQ(HeightMap(gl, gr, calib, kDesk, box, full).windowReachPx(), 4.0);
}

// A dark top at 2.5 cm on a plain background: the matcher carries the top's border across the
// background; with min_texture those matches are dropped, the border's own are kept where
// it crosses the epipolar lines.
TEST(HeightMap, MinTextureDropsMatchesOnSurfacesWithoutTexture) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const Corners3 top{cv::Vec3d(0.62, -0.09, 0.025), {0.62, 0.09, 0.025}, {0.82, 0.09, 0.025}, {0.82, -0.09, 0.025}};
  auto view = [&](const cv::Matx34d& P) {
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = camera::StereoCalibration::project(P, top[k]);
    return q;
  };
  const Quad ql = view(calib.P_L), qr = view(calib.P_R);
  const cv::Mat L = test::renderQuads({1024, 768}, 150, {{ql, 50}}), R = test::renderQuads({1024, 768}, 150, {{qr, 50}});
  const cv::Rect all(0, 0, L.cols, L.rows);
  // A ring 12-30 px outside the top, and its border.
  std::vector<cv::Point2d> ring, border;
  const cv::Point2d c = (ql[0] + ql[1] + ql[2] + ql[3]) * 0.25;
  for (int k = 0; k < 4; ++k)
    for (int i = 1; i < 20; ++i) {
      const cv::Point2d p = ql[k] + (ql[(k + 1) % 4] - ql[k]) * (i / 20.0);
      const cv::Point2d out = (p - c) * (1.0 / cv::norm(p - c));
      border.push_back(p);
      for (double off : {12.0, 20.0, 30.0}) ring.push_back(p + out * off);
    }
  auto seen = [](const std::vector<float>& h) {
    return static_cast<double>(std::count_if(h.begin(), h.end(), [](float x) { return x == x; })) / h.size();
  };
  HeightMapOptions o;
  const HeightMap plain(L, R, calib, kDesk, all, o);
  o.min_texture = 2.0;
  const HeightMap textured(L, R, calib, kDesk, all, o);
  EXPECT_GT(seen(plain.heightsAt(ring)), 0.5);
  EXPECT_LT(seen(textured.heightsAt(ring)), 0.05);
  // The two sides across the epipolar lines (the others have no step along them to match).
  EXPECT_GE(seen(textured.heightsAt(border)), 0.4);
  EXPECT_NEAR(median(textured.heightsAt(border)), 0.025, 0.01);
  o.min_texture = -1;
  EXPECT_THROW(HeightMap(L, R, calib, kDesk, all, o), Error);
}

TEST(HeightMap, RefusesWhatItCannotMatch) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(1);
  const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
  const cv::Rect all(0, 0, gl.cols, gl.rows);
  auto code = [&](const cv::Mat& a, const cv::Mat& b, const camera::StereoCalibration& c,
                  const cv::Rect& region, const HeightMapOptions& o) -> std::optional<ErrorCode> {
    try {
      HeightMap(a, b, c, kDesk, region, o);
    } catch (const Error& e) {
      return e.code();
    }
    return std::nullopt;
  };
  cv::Mat small;
  cv::resize(gr, small, {512, 384});
  EXPECT_EQ(code(gl, small, calib, all, {}), ErrorCode::kBadImage);
  EXPECT_EQ(code(r.left, r.right, calib, all, {}), ErrorCode::kBadImage);  // colour
  EXPECT_EQ(code(cv::Mat(), gr, calib, all, {}), ErrorCode::kBadImage);
  EXPECT_EQ(code(gl, gr, test::verticalRig(calib), all, {}), ErrorCode::kBadCalibration);
  EXPECT_EQ(code(gl, gr, calib, cv::Rect(-50, -50, 20, 20), {}), ErrorCode::kBadArgument);
  HeightMapOptions bad;
  bad.block_px = 4;
  EXPECT_EQ(code(gl, gr, calib, all, bad), ErrorCode::kBadArgument);
  bad = {};
  bad.max_height_m = bad.min_height_m;
  EXPECT_EQ(code(gl, gr, calib, all, bad), ErrorCode::kBadArgument);
  bad = {};
  bad.working_width_px = 32;
  EXPECT_EQ(code(gl, gr, calib, all, bad), ErrorCode::kBadArgument);
}

TEST(RectifiedPair, ItsRaysAndPlaneDisparitiesGiveBackTheWorld) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(2);
  const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
  const camera::RectifiedPair p = camera::rectifyPair(gl, gr, calib, 512);
  EXPECT_EQ(p.size, cv::Size(512, 384));
  for (const sim::BookTruth& b : r.truth.books)
    for (int k = 0; k < 4; ++k) {
      const cv::Vec3d X = b.corners_world[k];
      const cv::Point2d ideal = camera::StereoCalibration::project(calib.P_L, X);
      const cv::Vec3d q = p.ideal_to_rect * cv::Vec3d(ideal.x, ideal.y, 1.0);
      const double x = q[0] / q[2], y = q[1] / q[2];
      // The plane through the corner, level: its disparity there puts the point back.
      const double d = p.planeDisparity(x, y, cv::Vec3d(0, 0, 1), X[2]);
      ASSERT_GT(d, 0);
      EXPECT_LT(cv::norm(p.world(x, y, d) - X), 1e-9);
    }
  // The matcher's region: NaN outside it, disparities inside where the desk has texture.
  const cv::Rect region(100, 150, 200, 100);
  const cv::Mat d = camera::semiGlobalDisparities(p, 20, 90, 5, region);
  ASSERT_EQ(d.size(), p.size);
  cv::Mat outside = d.clone();
  outside(region).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside == outside), cv::countNonZero(outside == 0));
  EXPECT_GT(cv::countNonZero(d(region) == d(region)), region.area() / 2);
  EXPECT_THROW(camera::semiGlobalDisparities(p, 20, 10, 5), Error);
  EXPECT_THROW(camera::semiGlobalDisparities(p, 0, 90, 4), Error);
}

// The rectification maps are kept from one pair to the next: the same calibration gives the
// same rectified images, another one (distorting lenses, another working width) its own, and the
// first again the first's, bit for bit.
TEST(RectifiedPair, KeptMapsBelongToTheirCalibration) {
  const camera::StereoCalibration plain = sim::rigCalibration(sim::RigOptions());
  sim::RigOptions lens_rig;
  lens_rig.k1 = -0.15;
  const camera::StereoCalibration lens = sim::rigCalibration(lens_rig);
  const sim::StereoRender r = test::renderDesk(2);
  const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
  auto same = [](const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
  };
  const camera::RectifiedPair a = camera::rectifyPair(gl, gr, plain, 512);
  const camera::RectifiedPair b = camera::rectifyPair(gl, gr, lens, 512);
  const camera::RectifiedPair c = camera::rectifyPair(gl, gr, plain, 384);
  const camera::RectifiedPair again = camera::rectifyPair(gl, gr, plain, 512);
  EXPECT_FALSE(same(a.left, b.left));
  EXPECT_FALSE(same(a.right, b.right));
  EXPECT_EQ(c.size, cv::Size(384, 288));
  EXPECT_TRUE(same(a.left, again.left));
  EXPECT_TRUE(same(a.right, again.right));
  // A rig whose cameras are not parallel: the two views' maps differ, and each view keeps its
  // own (a first rectification against a second one that finds the maps kept).
  camera::StereoCalibration turned = plain;
  const camera::CameraPose R = camera::StereoCalibration::decompose(plain.P_R);
  const cv::Matx33d Ry(std::cos(0.02), 0, std::sin(0.02), 0, 1, 0, -std::sin(0.02), 0, std::cos(0.02));
  const cv::Matx33d Rt = Ry * R.R;
  const cv::Vec3d t = Ry * R.t;
  turned.P_R = R.K * cv::Matx34d(Rt(0, 0), Rt(0, 1), Rt(0, 2), t[0], Rt(1, 0), Rt(1, 1), Rt(1, 2), t[1],
                                 Rt(2, 0), Rt(2, 1), Rt(2, 2), t[2]);
  const camera::RectifiedPair first = camera::rectifyPair(gl, gr, turned, 448);
  const camera::RectifiedPair second = camera::rectifyPair(gl, gr, turned, 448);
  EXPECT_TRUE(same(first.left, second.left));
  EXPECT_TRUE(same(first.right, second.right));
  EXPECT_FALSE(same(first.left, first.right));
}

}  // namespace
}  // namespace rovis::stereo
