#include "camera/stereo_calibration.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/file_storage.h"

namespace rovis::camera {
namespace {

[[noreturn]] void fail(const std::string& what) { throw Error(ErrorCode::kBadCalibration, what); }

template <int R, int C>
bool allFinite(const cv::Matx<double, R, C>& m) {
  for (int i = 0; i < R * C; ++i)
    if (!std::isfinite(m.val[i])) return false;
  return true;
}

void checkProjection(const cv::Matx34d& P, const char* name) {
  if (!allFinite(P)) fail(std::string(name) + " has non-finite entries");
  const cv::Matx33d M = P.get_minor<3, 3>(0, 0);
  // Scale-free singularity test: the smallest singular value relative to the largest.
  cv::Mat w;
  cv::SVD::compute(cv::Mat(M), w, cv::SVD::NO_UV);
  const double smax = w.at<double>(0), smin = w.at<double>(2);
  if (!(smax > 0) || smin / smax < 1e-9)
    fail(std::string(name) + " is singular (its left 3x3 block has rank < 3): not a camera");
}

void checkLens(const Lens& lens, const char* name) {
  if (!allFinite(lens.K)) fail(std::string("K_") + name + " has non-finite entries");
  if (std::abs(cv::determinant(lens.K)) < 1e-12 || lens.K(2, 2) == 0)
    fail(std::string("K_") + name + " is singular");
  if (lens.D.empty()) return;
  const int n = static_cast<int>(lens.D.total());
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    fail(std::string("D_") + name + " must have 4, 5, 8, 12 or 14 coefficients, has " +
         std::to_string(n));
  if (!cv::checkRange(lens.D)) fail(std::string("D_") + name + " has non-finite entries");
}

bool distorts(const std::optional<Lens>& lens) {
  return lens && !lens->D.empty() && cv::countNonZero(lens->D != 0) > 0;
}

std::vector<cv::Point2d> undistortWith(const std::optional<Lens>& lens,
                                       const std::vector<cv::Point2d>& px) {
  if (!distorts(lens) || px.empty()) return px;
  std::vector<cv::Point2d> out;
  cv::undistortPoints(px, out, cv::Mat(lens->K), lens->D, cv::noArray(), cv::Mat(lens->K));
  return out;
}

std::vector<cv::Point2d> distortWith(const std::optional<Lens>& lens,
                                     const std::vector<cv::Point2d>& px) {
  if (!distorts(lens) || px.empty()) return px;
  const cv::Matx33d Kinv = lens->K.inv();
  std::vector<cv::Point3d> rays;
  for (const auto& p : px) {
    const cv::Vec3d r = Kinv * cv::Vec3d(p.x, p.y, 1.0);
    rays.emplace_back(r[0] / r[2], r[1] / r[2], 1.0);
  }
  std::vector<cv::Point2d> out;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(lens->K), lens->D, out);
  return out;
}

cv::Mat readMatrix(const cv::FileStorage& fs, const std::string& key, const std::string& path,
                   bool required) {
  const cv::FileNode node = fs[key];
  if (node.empty()) {
    if (required)
      throw Error(ErrorCode::kCorruptFile, path + ": missing key '" + key + "'");
    return {};
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw Error(ErrorCode::kCorruptFile, path + ": key '" + key + "' is not a matrix");
  }
  if (m.empty()) throw Error(ErrorCode::kCorruptFile, path + ": key '" + key + "' is empty");
  m.convertTo(m, CV_64F);
  return m;
}

template <int R, int C>
cv::Matx<double, R, C> toMatx(const cv::Mat& m, const std::string& key, const std::string& path) {
  if (m.rows != R || m.cols != C)
    throw Error(ErrorCode::kBadCalibration, path + ": '" + key + "' must be " +
                                                std::to_string(R) + "x" + std::to_string(C) +
                                                ", is " + std::to_string(m.rows) + "x" +
                                                std::to_string(m.cols));
  cv::Matx<double, R, C> out;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) out(r, c) = m.at<double>(r, c);
  return out;
}

}  // namespace

cv::Vec3d StereoCalibration::cameraCentre(const cv::Matx34d& P) {
  // C = -M^-1 p4
  const cv::Matx33d M = P.get_minor<3, 3>(0, 0);
  const cv::Vec3d p4(P(0, 3), P(1, 3), P(2, 3));
  return -(M.inv() * p4);
}

CameraPose StereoCalibration::decompose(const cv::Matx34d& P_in) {
  cv::Matx34d P = P_in;
  cv::Matx33d M = P.get_minor<3, 3>(0, 0);
  if (cv::determinant(M) < 0) {  // P and -P are one camera
    P = -P;
    M = -M;
  }
  cv::Matx33d U, Q;
  cv::RQDecomp3x3(M, U, Q);
  for (int i = 0; i < 3; ++i) {  // a negative focal length is a flipped axis
    if (U(i, i) >= 0) continue;
    for (int r = 0; r < 3; ++r) U(r, i) = -U(r, i);
    for (int c = 0; c < 3; ++c) Q(i, c) = -Q(i, c);
  }
  CameraPose p;
  p.t = U.inv() * cv::Vec3d(P(0, 3), P(1, 3), P(2, 3));
  p.K = U * (1.0 / U(2, 2));
  p.R = Q;
  return p;
}

cv::Matx44d StereoCalibration::worldFromCamera(const cv::Matx34d& P) {
  const CameraPose p = decompose(P);
  const cv::Matx33d Rt = p.R.t();
  const cv::Vec3d centre = -(Rt * p.t);
  cv::Matx44d T = cv::Matx44d::eye();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T(i, j) = Rt(i, j);
    T(i, 3) = centre[i];
  }
  return T;
}

bool StereoCalibration::isCameraFrame(const cv::Matx34d& P) {
  const CameraPose p = decompose(P);
  return cv::norm(p.R - cv::Matx33d::eye(), cv::NORM_INF) < 1e-9 &&
         cv::norm(p.t, cv::NORM_INF) < 1e-9;
}

StereoCalibration StereoCalibration::inLeftCameraFrame(cv::Matx44d* world_from_left) const {
  const cv::Matx44d T = worldFromCamera(P_L);
  StereoCalibration c = *this;
  c.P_L = P_L * T;
  c.P_R = P_R * T;
  if (world_from_left) *world_from_left = T;
  return c;
}

void StereoCalibration::check() const {
  if (image_size.width <= 0 || image_size.height <= 0)
    fail("image size must be positive, is " + std::to_string(image_size.width) + "x" +
         std::to_string(image_size.height));
  checkProjection(P_L, "P_L");
  checkProjection(P_R, "P_R");
  if (lens_L) checkLens(*lens_L, "L");
  if (lens_R) checkLens(*lens_R, "R");
  const cv::Vec3d cl = cameraCentre(P_L), cr = cameraCentre(P_R);
  const double baseline = cv::norm(cl - cr);
  if (!std::isfinite(baseline) || baseline < 1e-6)
    fail("P_L and P_R have the same camera centre: no stereo baseline to triangulate with");
  // The chain's lengths are metres (book heights, the desk's size, the depth range): a rig whose
  // cameras are more than kMaxBaselineM apart is a calibration in other units, most often
  // millimetres (a 12 cm rig then has a baseline of 120 "metres").
  if (baseline > kMaxBaselineM) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "P_L and P_R put the cameras %.4g m apart (at most %.0f m expected): the world "
                  "must be in metres (a calibration in millimetres is 1000 times too large)",
                  baseline, kMaxBaselineM);
    fail(what);
  }
}

cv::Matx33d StereoCalibration::fundamental() const {
  // F = [e_R]_x P_R P_L^+, with e_R = P_R C_L (Hartley & Zisserman, Eq. 9.1).
  const cv::Vec3d c = cameraCentre(P_L);
  const cv::Vec4d C(c[0], c[1], c[2], 1.0);
  const cv::Vec3d e = P_R * C;
  const cv::Matx33d ex(0, -e[2], e[1], e[2], 0, -e[0], -e[1], e[0], 0);
  cv::Mat pinv;
  cv::invert(cv::Mat(P_L), pinv, cv::DECOMP_SVD);
  const cv::Matx43d Pp(pinv);
  cv::Matx33d F = ex * P_R * Pp;
  const double n = cv::norm(F);
  if (n > 0) F *= 1.0 / n;
  return F;
}

std::vector<cv::Point2d> StereoCalibration::undistortLeft(const std::vector<cv::Point2d>& px) const {
  return undistortWith(lens_L, px);
}
std::vector<cv::Point2d> StereoCalibration::undistortRight(
    const std::vector<cv::Point2d>& px) const {
  return undistortWith(lens_R, px);
}

bool StereoCalibration::distortsLeft() const { return distorts(lens_L); }
bool StereoCalibration::distortsRight() const { return distorts(lens_R); }

std::vector<cv::Point2d> StereoCalibration::distortLeft(const std::vector<cv::Point2d>& px) const {
  return distortWith(lens_L, px);
}
std::vector<cv::Point2d> StereoCalibration::distortRight(const std::vector<cv::Point2d>& px) const {
  return distortWith(lens_R, px);
}

cv::Point2d StereoCalibration::project(const cv::Matx34d& P, const cv::Vec3d& X) {
  const cv::Vec3d x = P * cv::Vec4d(X[0], X[1], X[2], 1.0);
  return {x[0] / x[2], x[1] / x[2]};
}

StereoCalibration loadCalibration(const std::string& path) {
  cv::FileStorage fs = openForReading(path, "calibration");
  StereoCalibration c;
  c.P_L = toMatx<3, 4>(readMatrix(fs, "P_L", path, true), "P_L", path);
  c.P_R = toMatx<3, 4>(readMatrix(fs, "P_R", path, true), "P_R", path);
  const cv::FileNode w = fs["image_width"], h = fs["image_height"];
  if (w.empty() || h.empty())
    throw Error(ErrorCode::kCorruptFile, path + ": missing key 'image_width' or 'image_height'");
  if (!w.isInt() || !h.isInt())
    throw Error(ErrorCode::kCorruptFile, path + ": image_width and image_height must be integers");
  c.image_size = {static_cast<int>(w), static_cast<int>(h)};
  for (const char* side : {"L", "R"}) {
    const std::string ks = std::string("K_") + side, ds = std::string("D_") + side;
    const cv::Mat K = readMatrix(fs, ks, path, false);
    const cv::Mat D = readMatrix(fs, ds, path, false);
    if (K.empty() && D.empty()) continue;
    if (K.empty()) throw Error(ErrorCode::kCorruptFile, path + ": " + ds + " given without " + ks);
    Lens lens{toMatx<3, 3>(K, ks, path), D.empty() ? cv::Mat() : D.reshape(1, 1).clone()};
    (side[0] == 'L' ? c.lens_L : c.lens_R) = lens;
  }
  try {
    c.check();
  } catch (const Error& e) {
    throw Error(ErrorCode::kBadCalibration, path + ": " + e.what());
  }
  return c;
}

void saveCalibration(const StereoCalibration& c, const std::string& path) {
  cv::FileStorage fs = openForWriting(path, "calibration");
  fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
  fs << "P_L" << cv::Mat(c.P_L) << "P_R" << cv::Mat(c.P_R);
  if (c.lens_L) fs << "K_L" << cv::Mat(c.lens_L->K) << "D_L" << c.lens_L->D;
  if (c.lens_R) fs << "K_R" << cv::Mat(c.lens_R->K) << "D_R" << c.lens_R->D;
}

}  // namespace rovis::camera
