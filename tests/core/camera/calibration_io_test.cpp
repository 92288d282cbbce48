#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>

#include "camera/stereo_calibration.h"
#include "camera/triangulation.h"
#include "common/error.h"
#include "../../support/temp_dir.h"

namespace rovis::camera {
namespace {

namespace fs = std::filesystem;

class CalibrationIo : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return temp_.file(name); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
  }
  static StereoCalibration sample() {
    StereoCalibration c;
    c.P_L = cv::Matx34d(800, 0, 511.5, 0, 0, 800, 383.5, 0, 0, 0, 1, 0);
    c.P_R = cv::Matx34d(800, 0, 511.5, -96, 0, 800, 383.5, 0, 0, 0, 1, 0);
    c.image_size = {1024, 768};
    return c;
  }
  static void expectError(const std::string& p, ErrorCode code, const std::string& fragment) {
    try {
      loadCalibration(p);
      FAIL() << "no error for " << p;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  const rovis::test::TempDir temp_{"calib_io"};
};

TEST_F(CalibrationIo, RoundTripYamlAndXml) {
  for (const char* name : {"c.yml", "c.xml", "c.yaml"}) {
    StereoCalibration c = sample();
    Lens lens{cv::Matx33d(800, 0, 511.5, 0, 800, 383.5, 0, 0, 1), (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0, 0, 0)};
    c.lens_L = lens;
    c.lens_R = lens;
    saveCalibration(c, path(name));
    const StereoCalibration r = loadCalibration(path(name));
    EXPECT_LT(cv::norm(cv::Mat(r.P_L), cv::Mat(c.P_L)), 1e-9);
    EXPECT_LT(cv::norm(cv::Mat(r.P_R), cv::Mat(c.P_R)), 1e-9);
    EXPECT_EQ(r.image_size, c.image_size);
    ASSERT_TRUE(r.lens_L && r.lens_R);
    EXPECT_LT(cv::norm(r.lens_L->D, lens.D), 1e-12);
  }
}

TEST_F(CalibrationIo, MissingFile) { expectError(path("nope.yml"), ErrorCode::kFileNotFound, "nope.yml"); }

TEST_F(CalibrationIo, GarbageFile) {
  write("g.yml", "this is : : not [ yaml {{{");
  expectError(path("g.yml"), ErrorCode::kCorruptFile, "g.yml");
}

TEST_F(CalibrationIo, EmptyFile) {
  write("e.yml", "");
  EXPECT_THROW(loadCalibration(path("e.yml")), Error);
}

TEST_F(CalibrationIo, MissingKey) {
  write("m.yml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n");
  expectError(path("m.yml"), ErrorCode::kCorruptFile, "P_L");
}

TEST_F(CalibrationIo, WrongShape) {
  write("s.yml",
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "P_L: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [1,0,0,0,1,0,0,0,1]\n"
        "P_R: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [1,0,0,0,0,1,0,0,0,0,1,0]\n");
  expectError(path("s.yml"), ErrorCode::kBadCalibration, "3x4");
}

TEST_F(CalibrationIo, SingularProjection) {
  StereoCalibration c = sample();
  c.P_L = cv::Matx34d(800, 0, 511.5, 0, 1600, 0, 1023, 0, 0, 0, 0, 0);  // rank-deficient M
  saveCalibration(c, path("sing.yml"));
  expectError(path("sing.yml"), ErrorCode::kBadCalibration, "singular");
}

TEST_F(CalibrationIo, NonFiniteEntry) {
  StereoCalibration c = sample();
  c.P_R(0, 0) = std::numeric_limits<double>::quiet_NaN();
  saveCalibration(c, path("nan.yml"));
  expectError(path("nan.yml"), ErrorCode::kBadCalibration, "non-finite");
}

TEST_F(CalibrationIo, SameCameraCentre) {
  StereoCalibration c = sample();
  c.P_R = c.P_L;
  saveCalibration(c, path("same.yml"));
  expectError(path("same.yml"), ErrorCode::kBadCalibration, "same camera centre");
}

TEST_F(CalibrationIo, AWorldInMillimetres) {
  // The sample rig with every length in millimetres: its cameras are "metres" apart.
  StereoCalibration c = sample();
  const double baseline = cv::norm(StereoCalibration::cameraCentre(c.P_L) - StereoCalibration::cameraCentre(c.P_R));
  ASSERT_LT(baseline, StereoCalibration::kMaxBaselineM);
  for (cv::Matx34d* P : {&c.P_L, &c.P_R})
    for (int i = 0; i < 3; ++i) (*P)(i, 3) *= 1000;
  saveCalibration(c, path("mm.yml"));
  expectError(path("mm.yml"), ErrorCode::kBadCalibration, "millimetres");
}

TEST_F(CalibrationIo, BadImageSize) {
  write("sz.yml",
        "%YAML:1.0\n---\nimage_width: 0\nimage_height: 480\n"
        "P_L: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [800,0,320,0,0,800,240,0,0,0,1,0]\n"
        "P_R: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [800,0,320,-96,0,800,240,0,0,0,1,0]\n");
  expectError(path("sz.yml"), ErrorCode::kBadCalibration, "image size");
}

TEST_F(CalibrationIo, DistortionWithoutIntrinsics) {
  write("d.yml",
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "P_L: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [800,0,320,0,0,800,240,0,0,0,1,0]\n"
        "P_R: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [800,0,320,-96,0,800,240,0,0,0,1,0]\n"
        "D_L: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [0.1,0,0,0,0]\n");
  expectError(path("d.yml"), ErrorCode::kCorruptFile, "K_L");
}

TEST_F(CalibrationIo, UnwritablePath) {
  EXPECT_THROW(saveCalibration(sample(), "/nonexistent-dir/x/c.yml"), Error);
}

// With distortion, observed pixels are undistorted before triangulation: distort exact
// projections with OpenCV's model and recover the world point.
TEST(CalibrationLens, UndistortBeforeTriangulation) {
  StereoCalibration c;
  const cv::Matx33d K(800, 0, 511.5, 0, 800, 383.5, 0, 0, 1);
  c.P_L = cv::Matx34d(800, 0, 511.5, 0, 0, 800, 383.5, 0, 0, 0, 1, 0);
  c.P_R = cv::Matx34d(800, 0, 511.5, -96, 0, 800, 383.5, 0, 0, 0, 1, 0);
  c.image_size = {1024, 768};
  const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0.001, -0.001, 0);
  c.lens_L = Lens{K, D};
  c.lens_R = Lens{K, D};
  const cv::Vec3d X(0.15, -0.1, 1.1);
  std::vector<cv::Point3d> obj = {cv::Point3d(X[0], X[1], X[2])};
  std::vector<cv::Point2d> dl, dr;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, dl);
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(-0.12, 0, 0), K, D, dr);
  const auto ul = c.undistortLeft(dl), ur = c.undistortRight(dr);
  const auto t = triangulate(c.P_L, c.P_R, ul[0], ur[0]);
  EXPECT_LT(cv::norm(t.X - X), 1e-5);
  // Without undistortion the same pixels give a visibly wrong point.
  const auto wrong = triangulate(c.P_L, c.P_R, dl[0], dr[0]);
  EXPECT_GT(cv::norm(wrong.X - X), 1e-3);
}

}  // namespace
}  // namespace rovis::camera

namespace rovis::camera {
namespace {

// A camera's pose from its projection matrix, whatever the scale and sign of P: X_world = T
// X_camera, and the rig re-expressed in the left camera's frame projects every point as before.
TEST(CameraPose, WorldFromCameraUndoesKRt) {
  const cv::Matx33d K(800, 0.5, 320, 0, 790, 240, 0, 0, 1);
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.4, -0.9, 0.3), R);
  const cv::Vec3d centre(0.2, -0.5, 1.1);
  const cv::Vec3d t = -(R * centre);
  cv::Matx34d Rt;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rt(i, j) = R(i, j);
    Rt(i, 3) = t[i];
  }
  for (const double scale : {1.0, 2.5, -0.7}) {
    const cv::Matx34d P = (K * Rt) * scale;
    const cv::Matx44d T = StereoCalibration::worldFromCamera(P);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(T(i, j), R(j, i), 1e-9) << "scale " << scale;
      EXPECT_NEAR(T(i, 3), centre[i], 1e-9) << "scale " << scale;
    }
    // P T = K [I | 0] up to the scale.
    const cv::Matx34d PT = P * T;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j)
        EXPECT_NEAR(PT(i, j) / scale, j < 3 ? K(i, j) : 0.0, 1e-6) << i << "," << j;
  }
  StereoCalibration c;
  c.image_size = {640, 480};
  c.P_L = K * Rt;
  cv::Matx34d shifted = Rt;
  shifted(0, 3) -= 0.1;  // 10 cm to the right
  c.P_R = K * shifted;
  cv::Matx44d T;
  const StereoCalibration cam = c.inLeftCameraFrame(&T);
  EXPECT_NO_THROW(cam.check());
  const cv::Vec3d X = centre + R.t() * cv::Vec3d(0.1, -0.05, 1.0);  // 1 m in front of the left camera
  const cv::Vec4d Xh(X[0], X[1], X[2], 1);
  const cv::Vec4d Xc = T.inv() * Xh;  // the same point in the left camera's frame
  const cv::Vec3d Xcam(Xc[0], Xc[1], Xc[2]);
  EXPECT_GT(Xcam[2], 0);
  for (const bool left : {true, false}) {
    const cv::Point2d a = StereoCalibration::project(left ? c.P_L : c.P_R, X);
    const cv::Point2d b = StereoCalibration::project(left ? cam.P_L : cam.P_R, Xcam);
    EXPECT_LT(cv::norm(a - b), 1e-9);
  }
}

}  // namespace
}  // namespace rovis::camera
