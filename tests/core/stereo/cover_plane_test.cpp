#include <gtest/gtest.h>

#include "camera/triangulation.h"
#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"
#include "stereo/cover_plane.h"

namespace rovis::stereo {
namespace {

struct Rendered {
  camera::StereoCalibration calib;
  sim::StereoRender render;
  cv::Mat grey_L, grey_R;
  const sim::BookTruth* book = nullptr;  // the first book in full view, nothing on it
};

Rendered renderScene(uint64_t seed, double k1 = 0.0) {
  Rendered r;
  sim::RigOptions rig;
  rig.k1 = k1;
  r.calib = sim::rigCalibration(rig);
  r.render = sim::renderStereo(sim::generateScene(seed), rig, {}, {}, seed);
  r.grey_L = segmentation::toGrey(r.render.left);
  r.grey_R = segmentation::toGrey(r.render.right);
  for (const auto& b : r.render.truth.books)
    if (!r.book && b.occluded_left < 0.001 && b.occluded_right < 0.001 &&
        b.in_image_left > 0.999 && b.in_image_right > 0.999)
      r.book = &b;
  return r;
}

// The right pixel of world point X moved along the left camera's ray by `factor` of its range:
// the same left pixel, another depth.
cv::Point2d alongLeftRay(const camera::StereoCalibration& c, const cv::Vec3d& X, double factor) {
  const cv::Vec3d C = camera::StereoCalibration::cameraCentre(c.P_L);
  return camera::StereoCalibration::project(c.P_R, C + factor * (X - C));
}

double maxDistance(const Quad& a, const Quad& b) {
  double d = 0;
  for (int i = 0; i < 4; ++i) d = std::max(d, cv::norm(a[i] - b[i]));
  return d;
}

TEST(CoverPlane, RestoresTheDepthOfARightOutlineOffAlongTheEpipolarLines) {
  for (const uint64_t seed : {3u, 4u, 5u}) {
    const Rendered r = renderScene(seed);
    ASSERT_NE(r.book, nullptr) << seed;
    const auto& t = *r.book;
    Quad ir;
    for (int i = 0; i < 4; ++i) ir[i] = alongLeftRay(r.calib, t.corners_world[i], 1.025);
    ASSERT_GT(maxDistance(ir, t.corners_right), 1.5) << seed;  // 2.5 cm at a range of 1 m
    const auto p = refineCoverPlane(r.calib, r.grey_L, r.grey_R, t.corners_left, ir, {});
    ASSERT_TRUE(p) << seed;
    EXPECT_LT(maxDistance(p->ideal_right, t.corners_right), 0.5) << seed;
    EXPECT_GT(p->ncc_after, p->ncc_before) << seed;
    for (int i = 0; i < 4; ++i) {
      const auto X = camera::triangulate(r.calib.P_L, r.calib.P_R, t.corners_left[i], p->ideal_right[i]).X;
      EXPECT_LT(cv::norm(X - t.corners_world[i]), 0.005) << seed << " corner " << i;
    }
  }
}

// The same through lenses with radial distortion: the refinement works on ideal pixels and
// samples the delivered images through the lens model.
TEST(CoverPlane, RestoresTheDepthThroughADistortingLens) {
  const Rendered r = renderScene(3, -0.15);
  ASSERT_NE(r.book, nullptr);
  ASSERT_TRUE(r.calib.lens_R);
  const auto& t = *r.book;
  auto ideal = [](const std::vector<cv::Point2d>& v) {
    Quad q;
    std::copy(v.begin(), v.end(), q.begin());
    return q;
  };
  const Quad il = ideal(r.calib.undistortLeft({t.corners_left.begin(), t.corners_left.end()}));
  const Quad truth_r = ideal(r.calib.undistortRight({t.corners_right.begin(), t.corners_right.end()}));
  Quad ir;
  for (int i = 0; i < 4; ++i) ir[i] = alongLeftRay(r.calib, t.corners_world[i], 1.025);
  ASSERT_GT(maxDistance(ir, truth_r), 1.5);
  const auto p = refineCoverPlane(r.calib, r.grey_L, r.grey_R, il, ir, {});
  ASSERT_TRUE(p);
  EXPECT_LT(maxDistance(p->ideal_right, truth_r), 0.5);
}

TEST(CoverPlane, RestoresATiltFromOneCornerOff) {
  const Rendered r = renderScene(3);
  ASSERT_NE(r.book, nullptr);
  const auto& t = *r.book;
  Quad ir = t.corners_right;
  ir[0] = alongLeftRay(r.calib, t.corners_world[0], 0.97);  // that corner nearer, the others right
  const auto p = refineCoverPlane(r.calib, r.grey_L, r.grey_R, t.corners_left, ir, {});
  ASSERT_TRUE(p);
  EXPECT_LT(maxDistance(p->ideal_right, t.corners_right), 0.4);
}

TEST(CoverPlane, LeavesCornersAloneWhenTheCoverCannotTell) {
  const Rendered r = renderScene(3);
  ASSERT_NE(r.book, nullptr);
  const auto& t = *r.book;
  // A flat cover: nothing to correlate.
  const cv::Mat flat(r.grey_L.size(), CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(refineCoverPlane(r.calib, flat, flat, t.corners_left, t.corners_right, {}));
  // The whole cover hidden by a book lying on it.
  EXPECT_FALSE(refineCoverPlane(r.calib, r.grey_L, r.grey_R, t.corners_left, t.corners_right, {},
                                {toVec(t.corners_left)}));
  // The plane that fits is farther from the given corners than allowed.
  Quad ir;
  for (int i = 0; i < 4; ++i) ir[i] = alongLeftRay(r.calib, t.corners_world[i], 1.025);
  CoverPlaneOptions tight;
  tight.max_shift_px = 1.0;
  EXPECT_FALSE(refineCoverPlane(r.calib, r.grey_L, r.grey_R, t.corners_left, ir, tight));
}

TEST(CoverPlane, RejectsBadArguments) {
  const Rendered r = renderScene(3);
  ASSERT_NE(r.book, nullptr);
  const auto& t = *r.book;
  CoverPlaneOptions bad;
  bad.grid = 2;
  EXPECT_THROW(refineCoverPlane(r.calib, r.grey_L, r.grey_R, t.corners_left, t.corners_right, bad),
               Error);
  bad = {};
  bad.inset = 0.5;
  EXPECT_THROW(bad.check(), Error);
  bad = {};
  bad.max_shift_px = 0;
  EXPECT_THROW(bad.check(), Error);
  EXPECT_THROW(refineCoverPlane(r.calib, r.render.left, r.render.right, t.corners_left,
                                t.corners_right, {}),
               Error);  // colour images
  pipeline::ChainOptions o;
  o.cover_plane.min_visible = 0;
  EXPECT_THROW(o.check(), Error);
}

// The level plane that carries the left cover onto the right view: the top's height from the
// left outline alone, also where the right view's corners would put it elsewhere.
double topHeight(const sim::BookTruth& t) {
  double h = 0;
  for (const cv::Vec3d& X : t.corners_world) h += X[2] / 4;
  return h;
}

TEST(LevelCoverHeight, FindsTheTopsHeightFromTheLeftOutline) {
  const Plane desk{{0, 0, 1}, 0.0};  // the simulator's desk top
  for (const uint64_t seed : {3u, 4u, 5u, 6u}) {
    const Rendered r = renderScene(seed);
    ASSERT_NE(r.book, nullptr) << seed;
    const auto h = levelCoverHeight(r.calib, r.grey_L, r.grey_R, r.book->corners_left, desk, 0.0, 0.12);
    ASSERT_TRUE(h) << seed;
    EXPECT_NEAR(*h, topHeight(*r.book), 0.002) << seed;
    // A range that excludes the top: its best is at the range's end, not the top.
    if (topHeight(*r.book) < 0.025) continue;
    const auto low = levelCoverHeight(r.calib, r.grey_L, r.grey_R, r.book->corners_left, desk,
                                      0.0, topHeight(*r.book) - 0.02);
    if (low) {
      EXPECT_LT(*low, topHeight(*r.book) - 0.015) << seed;
    }
  }
}

TEST(LevelCoverHeight, FindsItThroughADistortingLens) {
  const Rendered r = renderScene(3, -0.15);
  ASSERT_NE(r.book, nullptr);
  ASSERT_TRUE(r.calib.lens_L);
  const auto v = r.calib.undistortLeft({r.book->corners_left.begin(), r.book->corners_left.end()});
  Quad il;
  std::copy(v.begin(), v.end(), il.begin());
  const auto h = levelCoverHeight(r.calib, r.grey_L, r.grey_R, il, Plane{{0, 0, 1}, 0.0}, 0.0, 0.12);
  ASSERT_TRUE(h);
  EXPECT_NEAR(*h, topHeight(*r.book), 0.002);
}

TEST(LevelCoverHeight, SaysNothingOnAFlatCoverAndRejectsBadArguments) {
  const Rendered r = renderScene(3);
  ASSERT_NE(r.book, nullptr);
  const Quad& q = r.book->corners_left;
  const Plane desk{{0, 0, 1}, 0.0};
  const cv::Mat flat(r.grey_L.size(), CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(levelCoverHeight(r.calib, flat, flat, q, desk, 0.0, 0.1));
  // An outline outside both images.
  Quad away = q;
  for (auto& p : away) p += cv::Point2d(5000, 0);
  EXPECT_FALSE(levelCoverHeight(r.calib, r.grey_L, r.grey_R, away, desk, 0.0, 0.1));
  EXPECT_THROW(levelCoverHeight(r.calib, r.render.left, r.render.right, q, desk, 0.0, 0.1), Error);
  EXPECT_THROW(levelCoverHeight(r.calib, cv::Mat(), r.grey_R, q, desk, 0.0, 0.1), Error);
  EXPECT_THROW(levelCoverHeight(r.calib, r.grey_L, r.grey_R, q, desk, 0.1, 0.0), Error);
  EXPECT_THROW(levelCoverHeight(r.calib, r.grey_L, r.grey_R, q, desk, 0.0, NAN), Error);
  LevelCoverOptions bad;
  bad.step_m = 0;
  EXPECT_THROW(levelCoverHeight(r.calib, r.grey_L, r.grey_R, q, desk, 0.0, 0.1, bad), Error);
  bad = {};
  bad.step_m = 1e-7;  // 10^6 steps
  EXPECT_THROW(levelCoverHeight(r.calib, r.grey_L, r.grey_R, q, desk, 0.0, 0.2, bad), Error);
  bad = {};
  bad.inset = 0.5;
  EXPECT_THROW(levelCoverHeight(r.calib, r.grey_L, r.grey_R, q, desk, 0.0, 0.1, bad), Error);
}

// In the chain: the books' positions against the simulator's truth, with and without the
// cover's plane (the left outlines, and so the books found, are the same).
TEST(CoverPlane, MoreThanHalvesTheChainsPositionError) {
  const sim::RigOptions rig;
  const auto calib = sim::rigCalibration(rig);
  pipeline::ChainOptions with, without;
  without.cover_plane.enabled = false;
  double sum_with = 0, sum_without = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const auto r = sim::renderStereo(sim::generateScene(seed), rig, {}, {}, seed);
    const auto a = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, with);
    const auto b = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, without);
    ASSERT_EQ(a.books.size(), b.books.size()) << seed;
    for (size_t k = 0; k < a.books.size(); ++k) {
      EXPECT_LT(maxCornerDistance(a.books[k].corners_left, b.books[k].corners_left), 1e-9);
      for (const auto& t : r.truth.books) {
        if (maxCornerDistance(a.books[k].corners_left, t.corners_left) > 8) continue;
        sum_with += cv::norm(a.books[k].frame.origin - t.centre);
        sum_without += cv::norm(b.books[k].frame.origin - t.centre);
        ++n;
      }
    }
  }
  ASSERT_GE(n, 8);
  EXPECT_LT(sum_with / n, 0.5 * sum_without / n)
      << "mean position error " << 1000 * sum_with / n << " mm with the cover's plane, "
      << 1000 * sum_without / n << " mm without";
}

// The chosen books' sides fitted to their own edges (ChainOptions::fit_sides) against their
// Hough lines, fitted to everything on them: the same books, lower yaw and position errors.
TEST(FitSides, LowerTheChainsYawError) {
  const sim::RigOptions rig;
  const auto calib = sim::rigCalibration(rig);
  pipeline::ChainOptions with, without;
  without.fit_sides = false;
  double psi_with = 0, psi_without = 0, pos_with = 0, pos_without = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const auto r = sim::renderStereo(sim::generateScene(seed), rig, {}, {}, seed);
    const auto a = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, with);
    const auto b = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, without);
    for (const auto& t : r.truth.books)
      for (const auto& x : a.books) {
        if (maxCornerDistance(x.corners_left, t.corners_left) > 8) continue;
        for (const auto& y : b.books) {
          if (maxCornerDistance(y.corners_left, t.corners_left) > 8) continue;
          psi_with += angleDifferenceDeg(x.frame.psi_deg, t.yaw_deg, 180.0);
          psi_without += angleDifferenceDeg(y.frame.psi_deg, t.yaw_deg, 180.0);
          pos_with += cv::norm(x.frame.origin - t.centre);
          pos_without += cv::norm(y.frame.origin - t.centre);
          ++n;
        }
      }
  }
  ASSERT_GE(n, 15);
  EXPECT_LT(psi_with, 0.85 * psi_without) << "mean Psi error " << psi_with / n << " degrees fitted, "
                                           << psi_without / n << " on the Hough lines";
  EXPECT_LT(pos_with, pos_without) << "mean position error " << 1000 * pos_with / n << " mm fitted, "
                                   << 1000 * pos_without / n << " on the Hough lines";
}

// Scene 11: a sheet of paper partly under book 0, its outline running along that book's border,
// triangulates 16 mm above the desk from its corners; its printed cover lies on the desk. The
// chain drops an outline whose cover plane is no book's top (and changes nothing else). The
// dense heights see the desk inside that outline as well (ChainOptions::max_interior_below),
// which is off in both runs here: this is the cover plane's test alone.
TEST(CoverPlane, AChosenOutlineWhoseCoverLiesOnTheDeskIsNoBook) {
  const sim::RigOptions rig;
  const auto calib = sim::rigCalibration(rig);
  pipeline::ChainOptions with, without;
  with.max_interior_below = without.max_interior_below = 1;
  without.cover_plane.enabled = false;
  const auto r = sim::renderStereo(sim::generateScene(11), rig, {}, {}, 11);
  const auto a = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, with);
  const auto b = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, without);
  const auto false_b = eval::diagnoseFalseDetections(r.truth, b.books);
  ASSERT_EQ(false_b.size(), 1u);
  EXPECT_EQ(false_b[0].kind, eval::FalseKind::kNoBook);
  EXPECT_TRUE(eval::diagnoseFalseDetections(r.truth, a.books).empty());
  EXPECT_EQ(eval::scoreScene(r.truth, a.books).found, eval::scoreScene(r.truth, b.books).found);
  EXPECT_EQ(a.books.size() + 1, b.books.size());
}

}  // namespace
}  // namespace rovis::stereo
