#include "camera/chessboard_calibration.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/file_storage.h"

namespace rovis::camera {

void ChessboardOptions::check() const {
  if (inner_corners.width < 2 || inner_corners.height < 2 || inner_corners.width > 100 ||
      inner_corners.height > 100)
    throw Error(ErrorCode::kBadArgument, "chessboard must have 2 to 100 inner corners along each side");
  if (inner_corners.width == inner_corners.height)
    throw Error(ErrorCode::kBadArgument,
                "chessboard with as many inner corners along x as along y: its orientation is "
                "ambiguous between views; use a board like 9x6");
  if (!(square_m > 0 && square_m < 10)) throw Error(ErrorCode::kBadArgument, "square size must be in (0, 10) metres");
  if (!(outlier_factor >= 1 && outlier_factor < 1e6) || !(outlier_min_px >= 0 && outlier_min_px < 1e6))
    throw Error(ErrorCode::kBadArgument, "outlier pair limits must be a factor >= 1 and a non-negative pixel count");
}

namespace {

cv::Mat grey(const cv::Mat& m) {
  if (m.type() == CV_8UC1) return m;
  cv::Mat g;
  if (m.type() == CV_8UC3) cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
  else if (m.type() == CV_8UC4) cv::cvtColor(m, g, cv::COLOR_BGRA2GRAY);
  else throw Error(ErrorCode::kBadImage, "chessboard images must be 8-bit grey or colour");
  return g;
}

}  // namespace

bool findChessboard(const cv::Mat& g, cv::Size board, std::vector<cv::Point2f>* corners) {
  if (g.empty() || g.type() != CV_8UC1) throw Error(ErrorCode::kBadImage, "chessboard detection needs an 8-bit grey image");
  if (!cv::findChessboardCorners(g, board, *corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return false;
  // Window: a third of the smallest distance between neighbouring corners, at most 11x11.
  double spacing = 1e9;
  for (int y = 0; y < board.height; ++y)
    for (int x = 0; x + 1 < board.width; ++x)
      spacing = std::min(spacing, cv::norm((*corners)[y * board.width + x + 1] - (*corners)[y * board.width + x]));
  const int win = std::max(2, std::min(5, static_cast<int>(spacing / 3)));
  cv::cornerSubPix(g, *corners, {win, win}, {-1, -1},
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  return true;
}

bool matchBoardOrder(const std::vector<cv::Point2f>& left, std::vector<cv::Point2f>* right) {
  if (left.size() < 2 || left.size() != right->size()) return false;
  const cv::Point2f a = left.back() - left.front(), b = right->back() - right->front();
  if (a.dot(b) >= 0) return false;
  std::reverse(right->begin(), right->end());
  return true;
}

namespace {

bool finite(const cv::Mat& m) { return cv::checkRange(m); }

void checkRigid(const cv::Matx44d& T, const std::string& what) {
  const cv::Matx33d R = T.get_minor<3, 3>(0, 0);
  const cv::Matx33d E = R.t() * R - cv::Matx33d::eye();
  bool ok = cv::checkRange(cv::Mat(T)) && cv::norm(E) < 1e-6 && std::abs(cv::determinant(R) - 1) < 1e-6 &&
            T(3, 0) == 0 && T(3, 1) == 0 && T(3, 2) == 0 && T(3, 3) == 1;
  if (!ok)
    throw Error(ErrorCode::kBadCalibration,
                what + " is not a rigid transform (orthonormal rotation, det +1, last row 0 0 0 1)");
}

}  // namespace

namespace {

// The inner-corner count of the board the images hold, when it is not the one asked for (the
// most common mistake of a calibration session): tried on the left images of the first two
// pairs where the asked board was not found, boards of 4 to 12 by 3 to 11 inner corners, largest
// first, so that a part of a larger board is never reported for it. Square boards are left out
// (their orientation is ambiguous, ChessboardOptions::check). Only on failure: about half a
// second per image.
std::optional<cv::Size> boardInImages(const std::vector<ChessboardPair>& pairs,
                                      const std::vector<std::string>& skipped, cv::Size asked) {
  std::vector<cv::Size> sizes;
  for (int w = 4; w <= 12; ++w)
    for (int h = 3; h < w; ++h) sizes.emplace_back(w, h);
  std::stable_sort(sizes.begin(), sizes.end(), [](const cv::Size& a, const cv::Size& b) { return a.area() > b.area(); });
  int tried = 0;
  for (const ChessboardPair& p : pairs) {
    if (tried == 2) break;
    if (std::find(skipped.begin(), skipped.end(), p.name) == skipped.end()) continue;
    ++tried;
    const cv::Mat g = grey(p.left);
    for (const cv::Size& s : sizes) {
      if (s == asked || s == cv::Size(asked.height, asked.width)) continue;
      std::vector<cv::Point2f> c;
      try {
        if (cv::findChessboardCorners(g, s, c, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE |
                                                   cv::CALIB_CB_FAST_CHECK))
          return s;
      } catch (const cv::Exception&) {
        // a size OpenCV does not take: not this board
      }
    }
  }
  return std::nullopt;
}

}  // namespace

ChessboardCalibration calibrateChessboard(const std::vector<ChessboardPair>& pairs,
                                          const ChessboardOptions& o,
                                          const std::optional<cv::Matx44d>& world_from_left) {
  o.check();
  if (world_from_left) checkRigid(*world_from_left, "the left camera's pose in the world");
  ChessboardCalibration out;
  out.inner_corners = o.inner_corners;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  cv::Size size;
  std::vector<cv::Point3f> board;
  for (int y = 0; y < o.inner_corners.height; ++y)
    for (int x = 0; x < o.inner_corners.width; ++x)
      board.emplace_back(static_cast<float>(x * o.square_m), static_cast<float>(y * o.square_m), 0.f);
  for (const ChessboardPair& p : pairs) {
    if (p.left.empty() || p.right.empty()) throw Error(ErrorCode::kBadImage, p.name + ": empty image");
    if (p.left.size() != p.right.size())
      throw Error(ErrorCode::kBadImage, p.name + ": left and right images differ in size");
    if (size.area() == 0) size = p.left.size();
    if (p.left.size() != size)
      throw Error(ErrorCode::kBadImage, p.name + ": " + std::to_string(p.left.cols) + "x" +
                                            std::to_string(p.left.rows) + " differs from the first pair's " +
                                            std::to_string(size.width) + "x" + std::to_string(size.height));
    std::vector<cv::Point2f> cl, cr;
    if (!findChessboard(grey(p.left), o.inner_corners, &cl) || !findChessboard(grey(p.right), o.inner_corners, &cr)) {
      out.skipped.push_back(p.name);
      continue;
    }
    if (matchBoardOrder(cl, &cr)) out.reordered.push_back(p.name);
    object.push_back(board);
    left.push_back(cl);
    right.push_back(cr);
    out.used.push_back(p.name);
  }
  if (object.size() < 3) {
    std::string hint;
    const auto held = boardInImages(pairs, out.skipped, o.inner_corners);
    if (held && o.find_board_size) {
      ChessboardOptions other = o;
      other.inner_corners = *held;
      other.find_board_size = false;
      ChessboardCalibration found = calibrateChessboard(pairs, other, world_from_left);
      found.board_size_found = true;
      return found;
    }
    if (held)
      hint = " (the images hold a board of " + std::to_string(held->width) + "x" + std::to_string(held->height) +
             " inner corners)";
    throw Error(ErrorCode::kBadArgument,
                "the " + std::to_string(o.inner_corners.width) + "x" + std::to_string(o.inner_corners.height) +
                    " chessboard was found in both images of only " + std::to_string(object.size()) + " of " +
                    std::to_string(pairs.size()) + " pairs; at least 3 are needed" + hint);
  }

  const int flags = (o.fix_aspect_ratio ? cv::CALIB_FIX_ASPECT_RATIO : 0) | (o.rational_model ? cv::CALIB_RATIONAL_MODEL : 0);
  cv::Mat K1, D1, K2, D2, R, T, E, F, stereo_errors;
  auto solve = [&] {
    K1.release(), D1.release(), K2.release(), D2.release();
    if (o.fix_aspect_ratio) K1 = cv::Mat::eye(3, 3, CV_64F), K2 = cv::Mat::eye(3, 3, CV_64F);
    std::vector<cv::Mat> rv_L, tv_L, rv_R, tv_R;
    out.rms_left_px = cv::calibrateCamera(object, left, size, K1, D1, rv_L, tv_L, flags);
    out.rms_right_px = cv::calibrateCamera(object, right, size, K2, D2, rv_R, tv_R, flags);
    out.rms_stereo_px = cv::stereoCalibrate(object, left, right, K1, D1, K2, D2, size, R, T, E, F, stereo_errors,
                                            cv::CALIB_FIX_INTRINSIC | (o.rational_model ? cv::CALIB_RATIONAL_MODEL : 0));
    // OpenCV hands the rational model back with 14 coefficients, the thin-prism and tilt terms 0:
    // k1 k2 p1 p2 k3 k4 k5 k6 are the model.
    for (cv::Mat* D : {&D1, &D2})
      if (o.rational_model && D->total() > 8) *D = D->reshape(1, 1).colRange(0, 8).clone();
    if (!finite(K1) || !finite(K2) || !finite(D1) || !finite(D2) || !finite(R) || !finite(T) ||
        !std::isfinite(out.rms_stereo_px))
      throw Error(ErrorCode::kBadCalibration, "the calibration did not converge (non-finite result)");
    auto viewRms = [&](const std::vector<cv::Point2f>& seen, const cv::Mat& rv, const cv::Mat& tv,
                       const cv::Mat& K, const cv::Mat& D) {
      std::vector<cv::Point2f> proj;
      cv::projectPoints(board, rv, tv, K, D, proj);
      double ss = 0;
      for (size_t k = 0; k < proj.size(); ++k) ss += cv::norm(proj[k] - seen[k]) * cv::norm(proj[k] - seen[k]);
      return std::sqrt(ss / static_cast<double>(proj.size()));
    };
    out.per_pair.clear();
    for (size_t i = 0; i < object.size(); ++i) {
      const double se = std::max(stereo_errors.at<double>(static_cast<int>(i), 0),
                                 stereo_errors.at<double>(static_cast<int>(i), 1));
      out.per_pair.push_back({out.used[i], viewRms(left[i], rv_L[i], tv_L[i], K1, D1),
                              viewRms(right[i], rv_R[i], tv_R[i], K2, D2), se});
    }
  };
  solve();
  // A pair whose two images do not show the board in one pose (cameras not triggered together,
  // the board moved between the exposures; a wrong detection in one image) fits each camera
  // alone but not the pair: its stereo error stands out. Such pairs are left out once.
  if (o.drop_outlier_pairs) {
    std::vector<double> e;
    for (const auto& p : out.per_pair) e.push_back(p.stereo_px);
    std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
    const double limit = std::max(o.outlier_min_px, o.outlier_factor * e[e.size() / 2]);
    std::vector<size_t> keep;
    for (size_t i = 0; i < out.per_pair.size(); ++i)
      if (out.per_pair[i].stereo_px <= limit) keep.push_back(i);
    if (keep.size() < out.per_pair.size() && keep.size() >= 3) {
      std::vector<std::vector<cv::Point3f>> o2;
      std::vector<std::vector<cv::Point2f>> l2, r2;
      std::vector<std::string> u2;
      size_t next = 0;
      for (size_t i = 0; i < out.per_pair.size(); ++i) {
        if (next < keep.size() && keep[next] == i) {
          o2.push_back(object[i]), l2.push_back(left[i]), r2.push_back(right[i]), u2.push_back(out.used[i]);
          ++next;
        } else {
          out.dropped.push_back(out.per_pair[i]);
        }
      }
      object = std::move(o2), left = std::move(l2), right = std::move(r2), out.used = std::move(u2);
      solve();
    }
  }

  // Left camera from world: the identity (world = left camera) or the inverse of its pose.
  cv::Matx44d left_from_world = cv::Matx44d::eye();
  if (world_from_left) left_from_world = world_from_left->inv();
  const cv::Matx33d KL(K1), KR(K2), RR(R);
  const cv::Vec3d t(T);
  const cv::Matx34d right_from_left(RR(0, 0), RR(0, 1), RR(0, 2), t[0], RR(1, 0), RR(1, 1), RR(1, 2), t[1],
                                    RR(2, 0), RR(2, 1), RR(2, 2), t[2]);
  const cv::Matx34d I(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
  StereoCalibration& c = out.calib;
  c.image_size = size;
  c.P_L = KL * I * left_from_world;
  c.P_R = KR * right_from_left * left_from_world;
  c.lens_L = Lens{KL, D1.reshape(1, 1).clone()};
  c.lens_R = Lens{KR, D2.reshape(1, 1).clone()};
  try {
    c.check();
  } catch (const Error& e) {
    throw Error(ErrorCode::kBadCalibration, std::string("calibration result rejected: ") + e.what());
  }
  out.baseline_m = cv::norm(StereoCalibration::cameraCentre(c.P_L) - StereoCalibration::cameraCentre(c.P_R));

  // Epipolar consistency in the ideal images of P: both directions, every corner.
  const cv::Matx33d Fm = c.fundamental();
  double sum = 0;
  int n = 0;
  for (size_t v = 0; v < left.size(); ++v) {
    const auto ul = c.undistortLeft(std::vector<cv::Point2d>(left[v].begin(), left[v].end()));
    const auto ur = c.undistortRight(std::vector<cv::Point2d>(right[v].begin(), right[v].end()));
    for (size_t i = 0; i < ul.size(); ++i) {
      const cv::Vec3d xl(ul[i].x, ul[i].y, 1), xr(ur[i].x, ur[i].y, 1);
      const cv::Vec3d lr = Fm * xl, ll = Fm.t() * xr;
      sum += std::abs(xr.dot(lr)) / std::hypot(lr[0], lr[1]) + std::abs(xl.dot(ll)) / std::hypot(ll[0], ll[1]);
      n += 2;
    }
  }
  out.mean_epipolar_px = n ? sum / n : 0;
  return out;
}

cv::Matx44d loadRigidTransform(const std::string& path, const std::string& key) {
  cv::FileStorage fs = openForReading(path, "transform");
  cv::Mat m;
  try {
    fs[key] >> m;
  } catch (const cv::Exception&) {
    throw Error(ErrorCode::kCorruptFile, path + ": key '" + key + "' is not a matrix");
  }
  if (m.empty()) throw Error(ErrorCode::kCorruptFile, path + ": missing key '" + key + "' (a 4x4 matrix)");
  if (m.rows != 4 || m.cols != 4 || m.channels() != 1)
    throw Error(ErrorCode::kCorruptFile, path + ": '" + key + "' must be a 4x4 matrix, is " +
                                             std::to_string(m.rows) + "x" + std::to_string(m.cols));
  m.convertTo(m, CV_64F);
  const cv::Matx44d T(m);
  checkRigid(T, path + ": '" + key + "'");
  return T;
}

}  // namespace rovis::camera
