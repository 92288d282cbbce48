#include "drivers/capture_stereo_camera.h"

#include <algorithm>
#include <cctype>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"

namespace rovis::drivers {

void CaptureOptions::check() const {
  if (left.empty()) throw Error(ErrorCode::kBadArgument, "camera: no source given");
  if (request_size.width < 0 || request_size.height < 0 || request_size.width > 16384 ||
      request_size.height > 16384)
    throw Error(ErrorCode::kBadArgument, "camera: requested size out of range");
  if (!fourcc.empty() && fourcc.size() != 4)
    throw Error(ErrorCode::kBadArgument, "camera: a FOURCC has four characters, not '" + fourcc + "'");
}

namespace {

bool isIndex(const std::string& s) {
  return !s.empty() && s.size() <= 3 && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// BGR, as StereoFrame wants it.
cv::Mat toBgr(const cv::Mat& m) {
  if (m.empty()) return m;
  cv::Mat out;
  if (m.depth() != CV_8U) return cv::Mat();
  if (m.channels() == 3) return m.clone();  // the capture reuses its buffer
  if (m.channels() == 1) cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
  else if (m.channels() == 4) cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
  return out;
}

std::string sizeText(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

std::unique_ptr<cv::VideoCapture> CaptureStereoCamera::open(const std::string& source, cv::Size request) const {
  auto cap = std::make_unique<cv::VideoCapture>();
  try {
    if (isIndex(source)) cap->open(std::stoi(source));
    else cap->open(source);
    if (cap->isOpened()) {
      if (!o_.fourcc.empty())
        cap->set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(o_.fourcc[0], o_.fourcc[1], o_.fourcc[2], o_.fourcc[3]));
      if (request.width > 0 && request.height > 0) {
        cap->set(cv::CAP_PROP_FRAME_WIDTH, request.width);
        cap->set(cv::CAP_PROP_FRAME_HEIGHT, request.height);
      }
    }
  } catch (const cv::Exception&) {
    cap->release();
  }
  if (!cap->isOpened()) throw Error(ErrorCode::kDevice, "camera: cannot open '" + source + "'");
  return cap;
}

CaptureStereoCamera::CaptureStereoCamera(const CaptureOptions& o,
                                         std::optional<camera::StereoCalibration> calibration,
                                         Clock clock)
    : o_(o), calib_(std::move(calibration)), clock_(std::move(clock)) {
  o_.check();
  if (calib_) calib_->check();
  const cv::Size lens = o_.request_size.width > 0 ? o_.request_size : calib_ ? calib_->image_size : cv::Size();
  request_ = lens.width > 0 && sideBySide() ? cv::Size(2 * lens.width, lens.height) : lens;
  left_ = open(o_.left, request_);
  if (!sideBySide()) right_ = open(o_.right, request_);
  StereoFrame f = read();  // throws kDevice / kBadImage
  size_ = f.left.size();
  if (calib_ && size_ != calib_->image_size)
    throw Error(ErrorCode::kBadImage, "camera delivers " + sizeText(size_) + " images but the calibration is for " +
                                          sizeText(calib_->image_size));
  first_ = std::move(f);
}

CaptureStereoCamera::~CaptureStereoCamera() = default;

StereoFrame CaptureStereoCamera::read() {
  auto source = [&](bool left) -> const std::string& { return left ? o_.left : o_.right; };
  // Grab both, then decode: the pair's exposures as close together as the devices allow.
  auto grabOne = [&](std::unique_ptr<cv::VideoCapture>& cap, bool left) {
    bool ok = false;
    try {
      ok = cap->grab();
    } catch (const cv::Exception&) {
      ok = false;
    }
    // A device that went away and came back (a USB camera re-enumerated, a stream that
    // broke), not a file at its end: files know their frame count, devices report none.
    bool finite = false;
    try {
      finite = cap->isOpened() && cap->get(cv::CAP_PROP_FRAME_COUNT) > 0;
    } catch (const cv::Exception&) {
      finite = false;
    }
    if (!ok && o_.reopen && !finite) {
      try {
        cap = open(source(left), request_);
        ok = cap->grab();
      } catch (const Error&) {
        ok = false;
      } catch (const cv::Exception&) {
        ok = false;
      }
    }
    if (!ok) throw Error(ErrorCode::kDevice, "camera: '" + source(left) + "' delivered no frame");
  };
  const double t0 = clock_();
  grabOne(left_, true);
  if (right_) grabOne(right_, false);
  const double t1 = clock_();
  auto retrieve = [&](cv::VideoCapture& cap, bool left) {
    cv::Mat m;
    try {
      cap.retrieve(m);
    } catch (const cv::Exception&) {
      m.release();
    }
    m = toBgr(m);
    if (m.empty()) throw Error(ErrorCode::kDevice, "camera: '" + source(left) + "' delivered an unreadable frame");
    return m;
  };
  StereoFrame f;
  if (right_) {
    f.left = retrieve(*left_, true);
    f.right = retrieve(*right_, false);
    if (f.left.size() != f.right.size())
      throw Error(ErrorCode::kBadImage, "camera: the left image is " + sizeText(f.left.size()) +
                                            " but the right one " + sizeText(f.right.size()));
  } else {
    const cv::Mat both = retrieve(*left_, true);
    if (both.cols % 2 != 0)
      throw Error(ErrorCode::kBadImage, "camera: a side-by-side frame must have an even width, not " +
                                            std::to_string(both.cols));
    const int w = both.cols / 2;
    f.left = both(cv::Rect(0, 0, w, both.rows)).clone();
    f.right = both(cv::Rect(w, 0, w, both.rows)).clone();
  }
  f.timestamp_s = 0.5 * (t0 + t1);
  if (calib_) f.calibration = *calib_;
  return f;
}

StereoFrame CaptureStereoCamera::grab() {
  StereoFrame f;
  if (first_) {
    f = std::move(*first_);
    first_.reset();
  } else {
    f = read();
    if (f.left.size() != size_)
      throw Error(ErrorCode::kDevice, "camera: a pair of " + sizeText(f.left.size()) + " after " +
                                          sizeText(size_) + " ones");
  }
  f.sequence = ++sequence_;
  return f;
}

}  // namespace rovis::drivers
