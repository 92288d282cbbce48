#include "camera/rectification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::camera {

namespace {

// Intrinsics of the image scaled by s (pixel centres at s (x + 0.5) - 0.5).
cv::Matx33d scaled(const cv::Matx33d& K, double s) {
  const cv::Matx33d S(s, 0, 0.5 * s - 0.5, 0, s, 0.5 * s - 0.5, 0, 0, 1);
  return S * K;
}

cv::Mat lensD(const std::optional<Lens>& lens) {
  return lens && !lens->D.empty() ? lens->D : cv::Mat::zeros(1, 5, CV_64F);
}

// cv::initUndistortRectifyMap's maps, kept for the last few inputs: a rig's calibration stays
// the same from one stereo pair to the next, and building the two maps is about a third of
// rectifying a pair. Keyed on the inputs' exact values; the maps are only read once built.
class RectifyMaps {
 public:
  void get(const cv::Matx33d& K, const cv::Mat& D, const cv::Mat& R, const cv::Mat& P,
           const cv::Size& size, cv::Mat* m1, cv::Mat* m2) {
    std::vector<double> key(K.val, K.val + 9);
    for (const cv::Mat* m : {&D, &R, &P}) {
      const cv::Mat d = m->reshape(1, 1);
      cv::Mat dd;
      d.convertTo(dd, CV_64F);
      key.insert(key.end(), dd.ptr<double>(), dd.ptr<double>() + dd.cols);
    }
    key.push_back(size.width);
    key.push_back(size.height);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (const Entry& e : entries_)
        if (e.key == key) {
          *m1 = e.m1;
          *m2 = e.m2;
          return;
        }
    }
    // Into new buffers: *m1 and *m2 may hold a kept entry's (the other camera's maps), which
    // initUndistortRectifyMap would overwrite in place.
    cv::Mat a, b;
    cv::initUndistortRectifyMap(cv::Mat(K), D, R, P, size, CV_16SC2, a, b);
    *m1 = a;
    *m2 = b;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (entries_.size() >= 4) entries_.erase(entries_.begin());
    entries_.push_back({std::move(key), a, b});
  }

 private:
  struct Entry {
    std::vector<double> key;
    cv::Mat m1, m2;
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

RectifyMaps& rectifyMaps() {
  static RectifyMaps maps;
  return maps;
}

}  // namespace

double RectifiedPair::planeDisparity(double x, double y, const cv::Vec3d& n, double d) const {
  // X = C + depth * ray; n . X = d.
  const cv::Vec3d ray = this->ray(x, y);
  const double den = n.dot(ray);
  if (std::abs(den) < 1e-12) return -1;
  const double depth = (d - n.dot(centre_L)) / den;
  return depth > 0 ? fb / depth : -1;
}

RectifiedPair rectifyPair(const cv::Mat& grey_L, const cv::Mat& grey_R,
                          const StereoCalibration& calib, int working_width_px) {
  calib.check();
  if (grey_L.empty() || grey_R.empty() || grey_L.type() != CV_8UC1 || grey_R.type() != CV_8UC1)
    throw Error(ErrorCode::kBadImage, "dense stereo needs two 8-bit grey images");
  if (grey_L.size() != grey_R.size() || grey_L.size() != calib.image_size)
    throw Error(ErrorCode::kBadImage, "dense stereo needs two images of the calibration's size");
  if (working_width_px < 16) throw Error(ErrorCode::kBadArgument, "dense stereo: working width below 16 px");
  const CameraPose L = StereoCalibration::decompose(calib.P_L),
                   R = StereoCalibration::decompose(calib.P_R);
  RectifiedPair out;
  const double s = std::min(1.0, static_cast<double>(working_width_px) / grey_L.cols);
  out.scale = s;
  out.size = cv::Size(std::max(16, static_cast<int>(std::lround(grey_L.cols * s))),
                      std::max(16, static_cast<int>(std::lround(grey_L.rows * s))));
  cv::Mat small_L, small_R;
  if (s < 1) {
    cv::resize(grey_L, small_L, out.size, 0, 0, cv::INTER_AREA);
    cv::resize(grey_R, small_R, out.size, 0, 0, cv::INTER_AREA);
  } else {
    small_L = grey_L;
    small_R = grey_R;
  }
  const cv::Matx33d K_L = scaled(L.K, s), K_R = scaled(R.K, s);
  const cv::Matx33d R_rel = R.R * L.R.t();
  const cv::Vec3d T_rel = R.t - R_rel * L.t;
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(K_L), lensD(calib.lens_L), cv::Mat(K_R), lensD(calib.lens_R), out.size,
                    cv::Mat(R_rel), cv::Mat(T_rel), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  const double f = P1.at<double>(0, 0);
  const double tx = P2.at<double>(0, 3), ty = P2.at<double>(1, 3);
  if (!(std::abs(tx) > 4 * std::abs(ty)) || !(f > 0))
    throw Error(ErrorCode::kBadCalibration,
                "dense stereo needs cameras side by side (rectified epipolar lines along rows)");
  out.fb = std::abs(tx);
  out.negative = tx > 0;
  cv::Mat m1, m2;
  rectifyMaps().get(K_L, lensD(calib.lens_L), R1, P1, out.size, &m1, &m2);
  cv::remap(small_L, out.left, m1, m2, cv::INTER_LINEAR);
  rectifyMaps().get(K_R, lensD(calib.lens_R), R2, P2, out.size, &m1, &m2);
  cv::remap(small_R, out.right, m1, m2, cv::INTER_LINEAR);

  // A rectified pixel (x, y) lies on the ray P1^-1 (x, y, 1) of the rectified left camera
  // (depth 1 there), whose frame is R1 times the left's; the ideal left pixel of P_L scaled by s
  // is K_L's image of the same ray.
  const cv::Matx33d R1m(R1), P1m(P1.colRange(0, 3));
  const cv::Matx33d S(s, 0, 0.5 * s - 0.5, 0, s, 0.5 * s - 0.5, 0, 0, 1);
  out.ideal_to_rect = P1m * R1m * K_L.inv() * S;
  out.rect_inv = P1m.inv();
  out.rect_to_left = R1m.t();
  out.left_to_world = L.R.t();
  out.centre_L = -(L.R.t() * L.t);
  return out;
}

cv::Mat semiGlobalDisparities(const RectifiedPair& pair, double min_abs_px, double max_abs_px,
                              int block_px, cv::Rect region) {
  if (!(min_abs_px >= 0) || !(max_abs_px > min_abs_px) || block_px < 1 || block_px % 2 == 0)
    throw Error(ErrorCode::kBadArgument, "dense stereo: bad disparity range or block size");
  const cv::Rect all(cv::Point(0, 0), pair.size);
  region = region.empty() ? all : region & all;
  cv::Mat out(pair.size, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  if (region.height < block_px || region.width < block_px) return out;
  const int lo = static_cast<int>(std::floor(min_abs_px));
  const int num = std::clamp((static_cast<int>(std::ceil(max_abs_px)) - lo + 15) / 16 * 16, 16, 256);
  // With the right camera to the left of the left one, disparities are negative.
  const int min_disp = pair.negative ? -(lo + num) : lo;
  const int b = block_px;
  auto sgbm = cv::StereoSGBM::create(min_disp, num, b, 8 * b * b, 32 * b * b, 1, 31, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  // A left pixel x is matched against right pixels x - d (x + d for negative disparities), so
  // the columns up to `reach` before (after) the region come along, padded beyond the image.
  const int reach = lo + num;
  const int c0 = pair.negative ? region.x : region.x - reach;
  const int c1 = pair.negative ? region.x + region.width + reach : region.x + region.width;
  const cv::Range cols(std::max(0, c0), std::min(pair.size.width, c1));
  const int pad_l = cols.start - c0, pad_r = c1 - cols.end;
  const cv::Range rows(region.y, region.y + region.height);
  cv::Mat pl, pr, padded;
  cv::copyMakeBorder(pair.left(rows, cols), pl, 0, 0, pad_l, pad_r, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(pair.right(rows, cols), pr, 0, 0, pad_l, pad_r, cv::BORDER_REPLICATE);
  sgbm->compute(pl, pr, padded);  // CV_16S, 16 x disparity
  const int first = region.x - c0;
  const short invalid = static_cast<short>((min_disp - 1) * 16);
  for (int y = 0; y < padded.rows; ++y) {
    const short* v = padded.ptr<short>(y) + first;
    float* o = out.ptr<float>(y + region.y) + region.x;
    for (int x = 0; x < region.width; ++x)
      if (v[x] > invalid) o[x] = std::abs(v[x] / 16.0f);
  }
  return out;
}

}  // namespace rovis::camera
