#include <gtest/gtest.h>

#include "../../support/synthetic.h"
#include "common/error.h"
#include "segmentation/boundary_segmentation.h"
#include "segmentation/line_explainer.h"
#include "segmentation/line_refinement.h"

#include <opencv2/imgproc.hpp>

namespace rovis::segmentation {
namespace {

ImageRoi whole(const cv::Mat& m) { return {cv::Rect(0, 0, m.cols, m.rows), {}, {}, {}}; }

TEST(BoundarySegmentation, FindsTheFourSidesOfARotatedRectangle) {
  const Quad q = test::rotatedRect({320, 240}, 260, 170, 20);
  const cv::Mat img = test::renderQuads({640, 480}, 60, {{q, 180}});
  BoundaryOptions o;
  const Segmentation s = segment(img, whole(img), o);
  ASSERT_GE(s.lines.size(), 4u);
  // Each true side has a Hough line within 1.5 degrees and 1.5 px.
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a = q[k], b = q[(k + 1) % 4];
    const cv::Point2d mid = (a + b) * 0.5, d = (b - a) / cv::norm(b - a);
    bool found = false;
    for (const auto& l : s.lines) {
      const double cross = std::abs(l.direction().x * d.y - l.direction().y * d.x);
      if (cross < std::sin(1.5 * CV_PI / 180) && std::abs(l.distance(mid)) < 1.5) found = true;
    }
    EXPECT_TRUE(found) << "side " << k;
  }
  // Strong, clean edges: the strongest four lines are the sides (no texture in this image).
  EXPECT_EQ(s.lines.size(), 4u);
}

// A grained desk: 75 long thin horizontal streaks across the whole image, broken every 40 px, so
// each collects far more votes than a book side but none has more than 40 contiguous pixels.
// The cap on lines (max_lines) keeps the rectangle's four sides, whose evidence is contiguous,
// instead of the 120 streaks with the most votes.
TEST(BoundarySegmentation, TheLineCapKeepsContiguousSidesOverAFloodOfGrain) {
  const Quad q = test::rotatedRect({420, 300}, 200, 140, 8);
  cv::Mat img = test::renderQuads({840, 600}, 120, {});
  for (int k = 0; k < 75; ++k) {
    const int y = 8 * k;
    for (int x0 = (k * 13) % 40; x0 < img.cols; x0 += 52)
      cv::line(img, {x0, y}, {std::min(img.cols - 1, x0 + 40), y}, cv::Scalar(0), 1);
  }
  // The book on top of the grain.
  const cv::Mat book = test::renderQuads(img.size(), 120, {{q, 200}});
  const cv::Mat inside = test::renderQuads(img.size(), 0, {{q, 255}}) > 127;
  book.copyTo(img, inside);
  BoundaryOptions o;
  o.max_lines = 1000;
  const Segmentation all = segment(img, whole(img), o);
  o.max_lines = 40;
  const Segmentation s = segment(img, whole(img), o);
  ASSERT_GT(all.lines.size(), 80u) << "the grain must flood the cap";
  ASSERT_EQ(static_cast<int>(s.lines.size()), o.max_lines);
  auto sideLine = [&](const std::vector<Line>& lines, int k) -> const Line* {
    const cv::Point2d a = q[k], b = q[(k + 1) % 4];
    const cv::Point2d mid = (a + b) * 0.5, d = (b - a) / cv::norm(b - a);
    for (const auto& l : lines) {
      const double cross = std::abs(l.direction().x * d.y - l.direction().y * d.x);
      if (cross < std::sin(1.5 * CV_PI / 180) && std::abs(l.distance(mid)) < 1.5) return &l;
    }
    return nullptr;
  };
  for (int k = 0; k < 4; ++k) {
    const Line* side = sideLine(all.lines, k);
    ASSERT_NE(side, nullptr) << "side " << k;
    // The streaks outvote it: the 40 lines with the most votes would not hold it.
    int stronger = 0;
    for (const auto& l : all.lines) stronger += l.votes > side->votes;
    EXPECT_GE(stronger, o.max_lines) << "side " << k;
    const bool found = sideLine(s.lines, k) != nullptr;
    EXPECT_TRUE(found) << "side " << k;
  }
}

// Two borders 1 degree and 1 px apart in (rho, theta) but 600 px from the origin, so 3.4-8.5 px
// apart where their edges are (a top's border and its side face's bottom edge): two lines, not
// one near-duplicate.
TEST(BoundarySegmentation, NearParallelBordersFarFromTheOriginStayTwoLines) {
  auto onLine = [](double rho, double theta_deg, double y) {
    const double t = theta_deg * CV_PI / 180;
    return cv::Point2d((rho - y * std::sin(t)) / std::cos(t), y);
  };
  const Quad wedge = {onLine(600, 5, 300), onLine(601, 6, 300), onLine(601, 6, 600),
                      onLine(600, 5, 600)};
  const cv::Mat img = test::renderQuads({800, 700}, 50, {{wedge, 200}});
  BoundaryOptions o;
  const Segmentation s = segment(img, whole(img), o);
  int at5 = 0, at6 = 0;
  for (const auto& l : s.lines) {
    const double deg = l.theta * 180 / CV_PI;
    if (std::abs(deg - 5) < 0.5 && std::abs(l.distance(onLine(600, 5, 450))) < 1.0) ++at5;
    if (std::abs(deg - 6) < 0.5 && std::abs(l.distance(onLine(601, 6, 450))) < 1.0) ++at6;
  }
  EXPECT_EQ(at5, 1);
  EXPECT_EQ(at6, 1);
  EXPECT_EQ(s.lines.size(), 2u);
}

TEST(BoundarySegmentation, LowThresholdIsFourTenthsOfHigh) {
  // A faint edge joined to a strong one survives hysteresis only if it is above 0.4 T_H.
  BoundaryOptions o;
  EXPECT_DOUBLE_EQ(o.low_ratio, 0.4);
  const Quad q = test::rotatedRect({160, 120}, 150, 100, 0);
  const cv::Mat img = test::renderQuads({320, 240}, 100, {{q, 200}});
  cv::Mat dx, dy;
  gradients(smoothRoi(img, whole(img), 1.2), &dx, &dy);
  const cv::Mat e1 = cannyEdges(dx, dy, whole(img), 90, 0.4);
  const cv::Mat e2 = cannyEdges(dx, dy, whole(img), 1500, 0.4);
  EXPECT_GT(cv::countNonZero(e1), 400);
  EXPECT_EQ(cv::countNonZero(e2), 0);
}

TEST(BoundarySegmentation, HoughThresholdRemovesShortLines) {
  const Quad big = test::rotatedRect({200, 200}, 200, 150, 10);
  const Quad small = test::rotatedRect({500, 300}, 60, 45, 50);
  const cv::Mat img = test::renderQuads({640, 480}, 50, {{big, 200}, {small, 200}});
  BoundaryOptions o;
  o.hough_threshold = 20;
  const size_t low = segment(img, whole(img), o).lines.size();
  o.hough_threshold = 80;
  const size_t high = segment(img, whole(img), o).lines.size();
  EXPECT_EQ(low, 8u);
  EXPECT_EQ(high, 4u);
}

// Sides of at most min_line_px own pixels are no lines at any T_HG (and claim nothing).
TEST(BoundarySegmentation, MinimumLineEvidence) {
  const Quad tiny = test::rotatedRect({300, 240}, 26, 22, 20);
  const cv::Mat img = test::renderQuads({640, 480}, 50, {{tiny, 200}});
  BoundaryOptions o;
  o.hough_threshold = 0;
  EXPECT_EQ(segment(img, whole(img), o).lines.size(), 0u);
  o.min_line_px = 15;
  EXPECT_EQ(segment(img, whole(img), o).lines.size(), 4u);
}

TEST(BoundarySegmentation, MaskAndRoiOffset) {
  const Quad q = test::rotatedRect({400, 300}, 200, 120, 0);
  const cv::Mat img = test::renderQuads({640, 480}, 50, {{q, 200}});
  ImageRoi roi{cv::Rect(250, 200, 300, 200), {}, {}, {}};
  const Segmentation s = segment(img, roi, {});
  ASSERT_EQ(s.lines.size(), 4u);
  // Lines are reported in full-image coordinates.
  bool top = false;
  for (const auto& l : s.lines) top |= std::abs(l.distance({400, 240})) < 1.5 && std::abs(l.normal().y) > 0.99;
  EXPECT_TRUE(top);
  // A mask that hides the right half removes the right side.
  roi.mask = cv::Mat::zeros(roi.rect.size(), CV_8U);
  roi.mask(cv::Rect(0, 0, 150, 200)).setTo(255);
  const Segmentation m = segment(img, roi, {});
  for (const auto& l : m.lines) EXPECT_GT(std::abs(l.distance({500, 300})), 3.0);
}

// A border whose gradient tilts over a stretch (a printed picture running up to a cover's edge
// turns it by 23-32 degrees over 10 rows of simulated scene 27): aligned over 28 and 30 rows
// either side, it has no run above the 30 pixels a line needs unless the tilted rows bridge the
// gap; a gradient turned further than bridge_tol_deg (an edge crossing the line) still splits it.
TEST(LineExplainer, ABorderWhoseGradientTiltsOverAStretchIsOneLine) {
  const int x = 40, y0 = 10, y1 = 80;  // the border: column x, rows [y0, y1)
  auto own = [&](double tilt_deg, double bridge_tol_deg) {
    cv::Mat edges = cv::Mat::zeros(100, 100, CV_8U), dx = cv::Mat::zeros(100, 100, CV_16S),
            dy = cv::Mat::zeros(100, 100, CV_16S);
    for (int y = y0; y < y1; ++y) {
      const bool tilted = y >= y0 + 28 && y < y1 - 30;  // 12 rows, more than max_gap_px
      const double a = tilted ? tilt_deg * CV_PI / 180.0 : 0.0;
      edges.at<uchar>(y, x) = 255;
      dx.at<short>(y, x) = static_cast<short>(std::lround(200 * std::cos(a)));
      dy.at<short>(y, x) = static_cast<short>(std::lround(200 * std::sin(a)));
    }
    BoundaryOptions o;
    o.bridge_tol_deg = bridge_tol_deg;
    LineExplainer e(edges, dx, dy, o);
    return e.explain(cv::Vec3f(static_cast<float>(x), 0.0f, static_cast<float>(y1 - y0)));
  };
  EXPECT_EQ(own(30, 45), 58);   // 28 + 30 aligned rows, one run
  EXPECT_EQ(own(30, 22.5), 0);  // no bridging (at most alignment_tol_deg): two runs of 28 and 30
  EXPECT_EQ(own(60, 45), 0);    // turned too far: not the border's own gradient
  EXPECT_EQ(own(0, 45), 70);    // all aligned
}

TEST(BoundarySegmentation, BadInput) {
  const cv::Mat img(100, 100, CV_8U, cv::Scalar(0));
  EXPECT_THROW(segment(cv::Mat(), whole(img), {}), Error);
  EXPECT_THROW(segment(img, {cv::Rect(50, 50, 100, 100), {}, {}, {}}, {}), Error);
  EXPECT_THROW(segment(cv::Mat(100, 100, CV_32F), whole(img), {}), Error);
  BoundaryOptions o;
  o.low_ratio = 0;
  EXPECT_THROW(o.check(), Error);
  o = {};
  o.hough_threshold = -1;
  EXPECT_THROW(o.check(), Error);
  o = {};
  o.bridge_tol_deg = 91;
  EXPECT_THROW(o.check(), Error);
}

// A book's border and, further along its line, another border 2.5 px lower: fitted to all its
// edges the line lies between them; fitted to the side between its corners it is the border.
TEST(LineRefinement, ASideFittedBetweenItsCornersIgnoresWhatElseLiesOnItsLine) {
  const Quad a = {cv::Point2d(100, 200), {300, 200}, {300, 300}, {100, 300}};
  const Quad b = {cv::Point2d(400, 202.5), {600, 202.5}, {600, 300}, {400, 300}};
  const cv::Mat both = test::renderQuads({700, 400}, 60, {{a, 180}, {b, 180}});
  const cv::Mat alone = test::renderQuads({700, 400}, 60, {{a, 180}});
  const BoundaryOptions o;
  const Segmentation s_both = segment(both, whole(both), o), s_alone = segment(alone, whole(alone), o);
  Line l;
  l.theta = CV_PI / 2;
  l.rho = 201;  // y = 201, 1 px below A's border and 1.5 px above B's
  auto y_at = [](const Line& line, double x) { return (line.rho - x * std::cos(line.theta)) / std::sin(line.theta); };
  std::vector<Line> reference = {l};
  refineLines(s_alone, o.alignment_tol_deg, {}, &reference);
  std::vector<Line> whole_line = {l};
  refineLines(s_both, o.alignment_tol_deg, {}, &whole_line);
  const auto side = fitSide(s_both, o.alignment_tol_deg, {100, 201}, {300, 201}, 0.15, {});
  ASSERT_TRUE(side.has_value());
  EXPECT_LT(std::abs(y_at(*side, 200) - y_at(reference[0], 200)), 0.05);
  EXPECT_LT(std::abs(y_at(*side, 110) - y_at(reference[0], 110)), 0.05);
  EXPECT_GT(std::abs(y_at(whole_line[0], 200) - y_at(reference[0], 200)), 0.3);
  // Nothing between the corners: no fit.
  EXPECT_FALSE(fitSide(s_both, o.alignment_tol_deg, {310, 201}, {390, 201}, 0.15, {}).has_value());
}

TEST(Line, IntersectionOfPerpendicularLines) {
  const Line a{10, 0, 0};             // x = 10
  const Line b{20, CV_PI / 2, 0};     // y = 20
  cv::Point2d p;
  ASSERT_TRUE(intersect(a, b, &p));
  EXPECT_NEAR(p.x, 10, 1e-12);
  EXPECT_NEAR(p.y, 20, 1e-12);
  EXPECT_FALSE(intersect(a, Line{30, 0, 0}, &p));
}

// JPEG halves the chroma's resolution: an isoluminant colour border becomes a ramp twice as wide.
// For an image decoded from JPEG the chroma is sharpened before the gradients (over the ROI and
// its margin); the grey level stays, and nothing changes for an image not marked so.
TEST(BoundarySegmentation, JpegChromaIsSharpenedOnlyWhenAsked) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(60, 150, 200));
  cv::rectangle(img, cv::Rect(83, 61, 157, 117), cv::Scalar(231, 120, 160), cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(), 2.0);  // what the chroma's subsampling does
  const ImageRoi roi{cv::Rect(40, 30, 240, 180), {}, {}, {}};
  BoundaryOptions o;
  EXPECT_EQ(edgeImage(img, roi, o).data, img.data);  // not decoded from JPEG: untouched
  o.jpeg_chroma = true;
  const cv::Mat grey_img(240, 320, CV_8U, cv::Scalar(100));
  EXPECT_EQ(edgeImage(grey_img, roi, o).data, grey_img.data);  // no chroma to sharpen
  const cv::Mat sharp = edgeImage(img, roi, o);
  ASSERT_EQ(sharp.size(), img.size());
  ASSERT_EQ(sharp.type(), img.type());
  cv::Mat ga, gb;
  cv::cvtColor(img, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(sharp, gb, cv::COLOR_BGR2GRAY);
  double grey_change = 0;
  cv::minMaxLoc(cv::abs(cv::Mat_<int>(ga) - cv::Mat_<int>(gb)), nullptr, &grey_change);
  EXPECT_LE(grey_change, 3.0);  // the grey level is left as it was (rounding in YCrCb)
  // The steepest colour step across the rectangle's left border (row 120), in any channel.
  auto steepest = [](const cv::Mat& m) {
    int best = 0;
    for (int x = 70; x < 96; ++x)
      for (int c = 0; c < 3; ++c)
        best = std::max(best, std::abs(m.at<cv::Vec3b>(120, x + 1)[c] - m.at<cv::Vec3b>(120, x)[c]));
    return best;
  };
  EXPECT_GT(steepest(sharp), steepest(img) + 5);
  // Far outside the ROI and its margin the image is as it was.
  EXPECT_EQ(sharp.at<cv::Vec3b>(0, 0), img.at<cv::Vec3b>(0, 0));
  o.chroma_sharpen_sigma_px = 0;
  EXPECT_THROW(o.check(), Error);
  o = {};
  o.chroma_sharpen_amount = 11;
  EXPECT_THROW(o.check(), Error);
}

}  // namespace
}  // namespace rovis::segmentation

namespace rovis::segmentation {
namespace {

// Two colours of (almost) equal grey value: no edge in grey, a clear one in colour.
TEST(BoundarySegmentation, IsoluminantColourEdgesAreFound) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(60, 150, 200));  // BGR: a warm wooden tone
  const cv::Scalar lavender(231, 120, 160);  // about the same luminance
  cv::Mat grey_a, grey_b;
  cv::cvtColor(cv::Mat(1, 1, CV_8UC3, cv::Scalar(60, 150, 200)), grey_a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(cv::Mat(1, 1, CV_8UC3, lavender), grey_b, cv::COLOR_BGR2GRAY);
  ASSERT_LT(std::abs(grey_a.at<uchar>(0) - grey_b.at<uchar>(0)), 12);
  cv::rectangle(img, cv::Rect(80, 60, 160, 120), lavender, cv::FILLED);
  const ImageRoi roi{cv::Rect(0, 0, 320, 240), {}, {}, {}};
  EXPECT_EQ(segment(img, roi, {}).lines.size(), 4u);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(segment(grey, roi, {}).lines.size(), 0u);
}

}  // namespace
}  // namespace rovis::segmentation
