// The chain on images delivered with a dark frame round them (roi/image_frame.h): the frame's
// inner border is no book, and the books inside are found as without it.
#include <gtest/gtest.h>

#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace rovis::pipeline {
namespace {

// Dark noise (0..10) over the outer `width` pixels of every side, BGR.
cv::Mat withFrame(const cv::Mat& bgr, int width) {
  cv::Mat out(bgr.size(), bgr.type());
  cv::RNG rng(11);
  rng.fill(out, cv::RNG::UNIFORM, 0, 11);
  const cv::Rect inner(width, width, bgr.cols - 2 * width, bgr.rows - 2 * width);
  bgr(inner).copyTo(out(inner));
  return out;
}

// Some corner of the outline within 12 px of an image corner: the frame as a "book".
bool isTheFrame(const Quad& q, const cv::Size& s) {
  int at_corner = 0;
  for (const cv::Point2d& c : {cv::Point2d(0, 0), cv::Point2d(s.width, 0), cv::Point2d(s.width, s.height),
                               cv::Point2d(0, s.height)})
    for (const auto& p : q) at_corner += cv::norm(p - c) < 12;
  return at_corner >= 2;
}

TEST(ImageFrameChain, TheFrameOfAWholeImageRoiIsNoBook) {
  const auto r = sim::renderStereo(sim::generateScene(4), {}, {}, {}, 4);
  const cv::Mat img = withFrame(r.left, 5);
  const cv::Rect whole(0, 0, img.cols, img.rows);
  ChainOptions off;
  off.frame.enabled = false;
  int frames_off = 0, frames_on = 0;
  for (const auto& b : recognizeView(img, whole, off).books) frames_off += isTheFrame(b.corners, img.size());
  const ViewResult on = recognizeView(img, whole, {});
  for (const auto& b : on.books) frames_on += isTheFrame(b.corners, img.size());
  EXPECT_GE(frames_off, 1);  // what the frame does without the trim
  EXPECT_EQ(frames_on, 0);
  EXPECT_EQ(on.roi.rect, cv::Rect(7, 7, img.cols - 14, img.rows - 14));
}

TEST(ImageFrameChain, BooksInsideAFramedPairAreFoundAsWithout) {
  const auto calib = sim::rigCalibration({});
  int found_plain = 0, found_framed = 0, false_framed = 0;
  for (int seed : {1, 2, 3}) {
    const auto r = sim::renderStereo(sim::generateScene(seed), {}, {}, {}, seed);
    found_plain += eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, {}).books).found;
    const auto sc = eval::scoreScene(
        r.truth, recognizeStereo(withFrame(r.left, 6), withFrame(r.right, 6), calib, std::nullopt, {}).books);
    found_framed += sc.found;
    false_framed += sc.false_detections;
  }
  EXPECT_GE(found_plain, 5);
  EXPECT_EQ(found_framed, found_plain);
  EXPECT_LE(false_framed, 1);
}

TEST(ImageFrameChain, AnRoiInsideTheFrameIsAClearError) {
  const auto r = sim::renderStereo(sim::generateScene(4), {}, {}, {}, 4);
  const cv::Mat img = withFrame(r.left, 40);
  try {
    recognizeView(img, cv::Rect(0, 0, 30, 30), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find("dark frame"), std::string::npos);
  }
}

}  // namespace
}  // namespace rovis::pipeline
