#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "roi/desk_geometry.h"
#include "roi/marker_roi.h"
#include "sim/desk_scene.h"
#include "../../support/temp_dir.h"

namespace rovis::roi {
namespace {

// A marker printed on white paper, seen through a known homography (marker plane metres ->
// pixels).
struct MarkerScene {
  cv::Mat grey;
  cv::Matx33d H;  // marker frame (u, v) metres -> pixels
};

MarkerScene makeScene(double side_m, int id, const cv::Matx33d& H) {
  cv::Mat marker;
  cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), id, 600, marker, 1);
  // Paper: marker plus a white border of 100 px (1/6 of the side) around it.
  cv::Mat paper(800, 800, CV_8U, cv::Scalar(255));
  marker.copyTo(paper(cv::Rect(100, 100, 600, 600)));
  const double px_per_m = 600 / side_m;
  // Paper pixel (x, y) -> marker frame (u, v) = ((x - 100) / ppm, (y - 100) / ppm).
  // Paper pixel centres are integers, so the marker edge is at paper coordinate 99.5.
  const cv::Matx33d paper_to_uv(1 / px_per_m, 0, -99.5 / px_per_m, 0, 1 / px_per_m, -99.5 / px_per_m, 0, 0, 1);
  MarkerScene s;
  s.H = H;
  s.grey = cv::Mat(768, 1024, CV_8U, cv::Scalar(90));
  cv::warpPerspective(paper, s.grey, cv::Mat(H * paper_to_uv), s.grey.size(), cv::INTER_AREA,
                      cv::BORDER_TRANSPARENT);
  return s;
}

cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d h = H * cv::Vec3d(p.x, p.y, 1);
  return {h[0] / h[2], h[1] / h[2]};
}

// A perspective view of the desk plane: 1500 px per metre, with some keystone.
const cv::Matx33d kH(1500, 150, 120, 40, 1100, 500, 0.05, 0.35, 1);

TEST(MarkerRoi, DetectsMarkerCornersSubPixel) {
  const MarkerScene s = makeScene(0.08, 0, kH);
  const auto m = detectMarker(s.grey, 0);
  ASSERT_TRUE(m.has_value());
  const cv::Point2d expect[4] = {apply(kH, {0, 0}), apply(kH, {0.08, 0}), apply(kH, {0.08, 0.08}),
                                 apply(kH, {0, 0.08})};
  for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(m->corners[k] - expect[k]), 0.7) << k << " " << m->corners[k] << " " << expect[k];
  EXPECT_FALSE(detectMarker(s.grey, 7).has_value());  // another id is not this desk's marker
}

TEST(MarkerRoi, DeskPolygonAndMask) {
  const MarkerScene s = makeScene(0.08, 0, kH);
  const auto m = detectMarker(s.grey, 0);
  ASSERT_TRUE(m);
  DeskGeometry g;
  g.desk_corners_uv = {{{-0.03, -0.05}, {0.4, -0.05}, {0.4, 0.25}, {-0.03, 0.25}}};
  const auto poly = deskPolygon(*m, g);
  // Extrapolated five marker sides out: pixel-level corner noise grows to several pixels.
  for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(poly[k] - apply(kH, g.desk_corners_uv[k])), 15.0);
  const ImageRoi roi = deskRoi(*m, g, s.grey.size(), 10);
  // The grown ROI still holds the true desk corners.
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(roi.contains(apply(kH, g.desk_corners_uv[k]))) << k;
  // Inside the desk, away from the marker: in the ROI. The marker's centre: cut out.
  EXPECT_TRUE(roi.contains(apply(kH, {0.3, 0.15})));
  EXPECT_FALSE(roi.contains(apply(kH, {0.04, 0.04})));
  // Well outside the desk polygon: not in the ROI.
  EXPECT_FALSE(roi.contains(apply(kH, {0.5, 0.35})));
  EXPECT_LT(roi.area(), roi.rect.area());
}

// A 2048x1536 render: the marker's cells are wider than ArUco's largest adaptive-threshold
// window, and at full and half resolution it is not found (seen with OpenCV 4.6 on this scene);
// the coarser pyramid levels find it, and the corners come from the full image.
TEST(MarkerRoi, LargeMarkerFromACoarserLevel) {
  const sim::RigOptions rig = sim::RigOptions().withImageSize({2048, 1536});
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(8), rig, {}, {}, 8);
  cv::Mat grey;
  cv::cvtColor(r.right, grey, cv::COLOR_BGR2GRAY);
  const auto m = detectMarker(grey, 0);
  ASSERT_TRUE(m.has_value());
  for (int k = 0; k < 4; ++k)
    EXPECT_LT(cv::norm(m->corners[k] - r.truth.marker_right[k]), 1.5) << k << " " << m->corners[k];
}

// The right view's marker from the left one's pose: within 2 px of the rendered truth, also
// through lenses with distortion; looked for there, the same corners as the search of the whole
// image; looked for in the wrong place, still found (the whole image's search).
TEST(MarkerRoi, RightMarkerWhereTheLeftOnePutsIt) {
  for (const bool lens : {false, true}) {
    sim::RigOptions rig;
    if (lens) rig.k1 = -0.15;
    const camera::StereoCalibration calib = sim::rigCalibration(rig);
    const sim::StereoRender r = sim::renderStereo(sim::generateScene(5), rig, {}, {}, 5);
    cv::Mat grey_L, grey_R;
    cv::cvtColor(r.left, grey_L, cv::COLOR_BGR2GRAY);
    cv::cvtColor(r.right, grey_R, cv::COLOR_BGR2GRAY);
    const auto left = detectMarker(grey_L, 0);
    ASSERT_TRUE(left) << lens;
    const auto expected = markerInRightView(*left, calib, 0.08);
    ASSERT_TRUE(expected) << lens;
    for (int k = 0; k < 4; ++k)
      EXPECT_LT(cv::norm((*expected)[k] - r.truth.marker_right[k]), 2.0) << lens << " " << k << " " << (*expected)[k];
    const auto whole = detectMarker(grey_R, 0);
    const auto near = detectMarkerNear(grey_R, 0, *expected);
    ASSERT_TRUE(whole && near) << lens;
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(near->corners[k] - whole->corners[k]), 0.01) << lens << " " << k;
    std::array<cv::Point2d, 4> wrong = *expected;
    for (cv::Point2d& c : wrong) c += cv::Point2d(400, -200);
    const auto found = detectMarkerNear(grey_R, 0, wrong);
    ASSERT_TRUE(found) << lens;
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(found->corners[k] - whole->corners[k]), 0.01) << lens << " " << k;
    // The same cameras with both matrices scaled by -1 (a calibration holds them up to scale).
    camera::StereoCalibration negative = calib;
    negative.P_L *= -1.0;
    negative.P_R *= -1.0;
    const auto same = markerInRightView(*left, negative, 0.08);
    ASSERT_TRUE(same) << lens;
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm((*same)[k] - (*expected)[k]), 1e-6) << lens << " " << k;
    EXPECT_FALSE(markerInRightView(*left, calib, 0.0));
    EXPECT_FALSE(markerInRightView(*left, calib, NAN));
  }
  const cv::Mat grey(480, 640, CV_8U, cv::Scalar(120));
  EXPECT_FALSE(detectMarkerNear(grey, 0, {{{1e9, 0}, {0, 0}, {0, 1}, {1, 1}}}));
  EXPECT_THROW(detectMarkerNear(cv::Mat(), 0, {}), Error);
}

TEST(MarkerRoi, MarkerNotInView) {
  const cv::Mat grey(480, 640, CV_8U, cv::Scalar(120));
  EXPECT_FALSE(detectMarker(grey, 0).has_value());
  EXPECT_THROW(detectMarker(cv::Mat(), 0), Error);
}

TEST(MarkerRoi, ExplicitRoiOverridesAndIsChecked) {
  const ImageRoi r = explicitRoi({10, 20, 300, 200}, {640, 480});
  EXPECT_EQ(r.rect, cv::Rect(10, 20, 300, 200));
  EXPECT_TRUE(r.mask.empty());
  EXPECT_THROW(explicitRoi({500, 400, 300, 200}, {640, 480}), Error);
  EXPECT_THROW(explicitRoi({-1, 0, 100, 100}, {640, 480}), Error);
  EXPECT_THROW(explicitRoi({0, 0, 8, 8}, {640, 480}), Error);
}

TEST(DeskGeometry, FileRoundTripAndErrors) {
  namespace fs = std::filesystem;
  const rovis::test::TempDir temp("desk");
  const fs::path& dir = temp.path();
  DeskGeometry g;
  g.marker_id = 3;
  g.marker_size_m = 0.1;
  g.desk_corners_uv[2] = {1.0, 0.5};
  saveDeskGeometry(g, (dir / "d.yml").string());
  const DeskGeometry r = loadDeskGeometry((dir / "d.yml").string());
  EXPECT_EQ(r.marker_id, 3);
  EXPECT_DOUBLE_EQ(r.marker_size_m, 0.1);
  EXPECT_DOUBLE_EQ(r.desk_corners_uv[2].x, 1.0);
  EXPECT_THROW(loadDeskGeometry((dir / "none.yml").string()), Error);
  std::ofstream(dir / "bad.yml") << "%YAML:1.0\n---\nmarker_size_m: -1.\n";
  EXPECT_THROW(loadDeskGeometry((dir / "bad.yml").string()), Error);
  std::ofstream(dir / "junk.yml") << "{{{{ not yaml";
  EXPECT_THROW(loadDeskGeometry((dir / "junk.yml").string()), Error);
}

}  // namespace
}  // namespace rovis::roi
