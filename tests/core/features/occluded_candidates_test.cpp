// Candidates of books partly hidden by an object in front (findCandidates with Occluders).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "../../support/synthetic.h"
#include "common/error.h"
#include "features/book_candidates.h"

namespace rovis::features {
namespace {

using segmentation::Line;
using segmentation::Segmentation;

ImageRoi whole(const cv::Mat& m) { return {cv::Rect(0, 0, m.cols, m.rows), {}, {}, {}}; }

// A point of the book's own frame (u along its length, v across), centre c, turned by deg.
cv::Point2d local(cv::Point2d c, double deg, double u, double v) {
  const double a = deg * CV_PI / 180;
  return c + cv::Point2d(std::cos(a) * u - std::sin(a) * v, std::sin(a) * u + std::cos(a) * v);
}

Quad localQuad(cv::Point2d c, double deg, double u0, double u1, double v0, double v1) {
  return orderTopLeftClockwise(
      {local(c, deg, u0, v0), local(c, deg, u1, v0), local(c, deg, u1, v1), local(c, deg, u0, v1)});
}

// The occluder as the chain marks it: its outline filled, grown by 3 px, as bit 0.
Occluders occludersOf(const std::vector<Quad>& quads, cv::Size size) {
  Occluders o;
  o.labels = cv::Mat::zeros(size, CV_8U);
  for (size_t j = 0; j < quads.size(); ++j) {
    cv::Mat one = cv::Mat::zeros(size, CV_8U);
    std::vector<cv::Point> pts;
    for (const auto& p : quads[j]) pts.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::fillConvexPoly(one, pts, 255);
    cv::dilate(one, one, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
    cv::Mat bit;
    cv::bitwise_and(one, cv::Scalar(1u << j), bit);
    cv::bitwise_or(o.labels, bit, o.labels);
    o.outlines.push_back(quads[j]);
  }
  return o;
}

const Candidate* nearest(const std::vector<Candidate>& cands, const Quad& q, double* dist) {
  const Candidate* best = nullptr;
  *dist = 1e9;
  for (const auto& c : cands) {
    const double d = maxCornerDistance(c.corners, q);
    if (d < *dist) *dist = d, best = &c;
  }
  return best;
}

// A book 260 x 160 px with an object lying across its right end: of that end only 22 px by the
// top-right corner are seen (too short for a Hough line), the bottom-right corner and 40 px of
// the bottom border are hidden, 13 % of the area.
struct Scene {
  cv::Point2d c{300, 240};
  double deg = 10;
  Quad book = localQuad(c, deg, -130, 130, -80, 80);
  Quad cover = localQuad(c, deg, 90, 200, -58, 120);
  cv::Mat img = test::renderQuads({640, 480}, 60, {{book, 190}, {cover, 120}});
  Segmentation s = segmentation::segment(img, whole(img), {});
};

TEST(OccludedCandidates, ABookWhoseHiddenSideHasNoHoughLine) {
  const Scene sc;
  double d = 0;
  // The plain search cannot see the book: its right end has no line.
  nearest(findCandidates(sc.s, {}), sc.book, &d);
  EXPECT_GT(d, 10.0);
  // With the object in front known, the end's seen stretch gives its line, the hidden corner
  // is where the lines meet.
  const Occluders occ = occludersOf({sc.cover}, sc.img.size());
  const auto lines = hiddenSideLines(sc.s,
                                     [&] {
                                       LineSupport l(sc.s, FeatureOptions{}.support_tolerance_px,
                                                     FeatureOptions{}.alignment_tol_deg);
                                       l.hide(occ.labels);
                                       return l;
                                     }(),
                                     occ.labels, sc.s.lines, {});
  ASSERT_FALSE(lines.empty());
  const auto cands = findCandidates(sc.s, {}, nullptr, &occ);
  const Candidate* c = nearest(cands, sc.book, &d);
  ASSERT_NE(c, nullptr);
  EXPECT_LT(d, 2.5);
  EXPECT_NEAR(c->hidden_area, 40.0 * 138 / (260 * 160), 0.04);
  EXPECT_GT(c->hidden_perimeter, 0.1);
  EXPECT_GT(c->minSupport(), 0.8);  // over what is seen
  // It is the hidden side's line that closes the outline: asked for a longer seen stretch than
  // there is, no outline.
  FeatureOptions longer;
  longer.hidden_side_min_seen_px = 40;
  nearest(findCandidates(sc.s, longer, nullptr, &occ), sc.book, &d);
  EXPECT_GT(d, 10.0);
  // Only outlines that run under the occluder are reported: not the occluder itself.
  nearest(cands, sc.cover, &d);
  EXPECT_GT(d, 10.0);
}

// The search under occluders may start from the plain search's edge evidence: the same
// outlines, and the plain search's copy is left as it was (the occluders are marked in a copy).
// Evidence built with other tolerances is not used.
TEST(OccludedCandidates, ReusesThePlainSearchsEdgeEvidence) {
  const Scene sc;
  const Occluders occ = occludersOf({sc.cover}, sc.img.size());
  std::shared_ptr<const LineSupport> plain;
  const auto first = findCandidates(sc.s, {}, nullptr, nullptr, nullptr, &plain);
  ASSERT_NE(plain, nullptr);
  EXPECT_EQ(plain->crosses(0), 0);  // not marked
  const auto fresh = findCandidates(sc.s, {}, nullptr, &occ);
  const auto reused = findCandidates(sc.s, {}, nullptr, &occ, plain);
  ASSERT_FALSE(fresh.empty());
  ASSERT_EQ(reused.size(), fresh.size());
  for (size_t i = 0; i < fresh.size(); ++i) {
    EXPECT_EQ(reused[i].lines, fresh[i].lines);
    EXPECT_EQ(maxCornerDistance(reused[i].corners, fresh[i].corners), 0.0);
    EXPECT_EQ(reused[i].hidden_area, fresh[i].hidden_area);
  }
  for (size_t i = 0; i < sc.s.lines.size(); ++i) EXPECT_EQ(plain->crosses(static_cast<int>(i)), 0);
  EXPECT_EQ(findCandidates(sc.s, {}, nullptr, nullptr, plain).size(), first.size());
  // A support that does not back sides at all (tolerance 0, alignment within 0.01 degrees) would
  // leave no outline; it is rebuilt with the options' tolerances instead.
  const auto strict = std::make_shared<const LineSupport>(sc.s, 0.0, 0.01);
  FeatureOptions strict_options;
  strict_options.support_tolerance_px = 0.0;
  strict_options.alignment_tol_deg = 0.01;
  EXPECT_TRUE(findCandidates(sc.s, strict_options).empty());
  std::shared_ptr<const LineSupport> used;
  EXPECT_EQ(findCandidates(sc.s, {}, nullptr, nullptr, strict, &used).size(), first.size());
  EXPECT_NE(used, strict);
  // Nor is one of another segmentation (another image: its edges are not these).
  const Segmentation other = segmentation::segment(sc.img.clone(), whole(sc.img), {});
  const auto foreign = std::make_shared<const LineSupport>(other, FeatureOptions{}.support_tolerance_px,
                                                           FeatureOptions{}.alignment_tol_deg);
  EXPECT_TRUE(foreign->builtFor(other, FeatureOptions{}.support_tolerance_px, FeatureOptions{}.alignment_tol_deg));
  EXPECT_FALSE(foreign->builtFor(sc.s, FeatureOptions{}.support_tolerance_px, FeatureOptions{}.alignment_tol_deg));
  findCandidates(sc.s, {}, nullptr, nullptr, foreign, &used);
  EXPECT_NE(used, foreign);
  EXPECT_TRUE(plain->builtFor(sc.s, FeatureOptions{}.support_tolerance_px, FeatureOptions{}.alignment_tol_deg));
}

TEST(OccludedCandidates, AnOutlineHiddenTooMuchIsNoBook) {
  const Scene sc;
  // The same object covering 60 % of the book.
  const Quad big = localQuad(sc.c, sc.deg, -30, 200, -58, 120);
  const cv::Mat img = test::renderQuads({640, 480}, 60, {{sc.book, 190}, {big, 120}});
  const Segmentation s = segmentation::segment(img, whole(img), {});
  const Occluders occ = occludersOf({big}, img.size());
  double d = 0;
  nearest(findCandidates(s, {}, nullptr, &occ), sc.book, &d);
  EXPECT_GT(d, 10.0);
  // It is the hidden area that rules it out.
  FeatureOptions any;
  any.max_hidden_area = 1.0;
  const Candidate* c = nearest(findCandidates(s, any, nullptr, &occ), sc.book, &d);
  ASSERT_NE(c, nullptr);
  EXPECT_LT(d, 2.5);
  EXPECT_GT(c->hidden_area, 0.45);
}

TEST(OccludedCandidates, AnOccluderInsideTheOutlineIsPartOfIt) {
  // A cover part (a printed block) inside the book, marked as an occluder: it hides nothing of
  // the book, whose plain outline is not repeated.
  const Quad book = test::rotatedRect({320, 240}, 240, 160, 12);
  const Quad block = test::rotatedRect({340, 236}, 120, 80, 12);
  const cv::Mat img = test::renderQuads({640, 480}, 60, {{book, 190}, {block, 90}});
  const Segmentation s = segmentation::segment(img, whole(img), {});
  double d = 0;
  nearest(findCandidates(s, {}), book, &d);
  ASSERT_LT(d, 2.5);
  const Occluders occ = occludersOf({block}, img.size());
  nearest(findCandidates(s, {}, nullptr, &occ), book, &d);
  EXPECT_GT(d, 10.0);
}

TEST(OccludedCandidates, SeenCountsExcludeHiddenSamples) {
  const cv::Mat img =
      test::renderQuads({400, 400}, 60, {{test::rotatedRect({200, 200}, 300, 200, 3), 190}});
  const Segmentation s = segmentation::segment(img, whole(img), {});
  ASSERT_FALSE(s.lines.empty());
  LineSupport sup(s, 1.5, 22.5);
  // Columns 200-259 hidden by occluder 0, from 260 on by occluder 1.
  cv::Mat labels = cv::Mat::zeros(img.size(), CV_8U);
  labels.colRange(200, 260).setTo(1);
  labels.colRange(260, 400).setTo(2);
  sup.hide(labels);
  int line = -1;  // a near-horizontal border
  for (size_t i = 0; i < s.lines.size() && line < 0; ++i)
    if (std::abs(std::cos(s.lines[i].theta)) < 0.2) line = static_cast<int>(i);
  ASSERT_GE(line, 0);
  const Line& l = s.lines[line];
  auto at = [&](double x) {
    return cv::Point2d(x, (l.rho - x * std::cos(l.theta)) / std::sin(l.theta));
  };
  EXPECT_EQ(sup.crosses(line), 3);
  // Both occluders excused (the prefix-sum path): the seen part is columns 60-199.
  int h = 0;
  SideCount all = sup.countSeen(line, at(60), at(330), 3, &h);
  const SideCount left = sup.count(line, at(60), at(199));
  EXPECT_EQ(h, 330 - 200 + 1);
  EXPECT_EQ(all.samples, left.samples);
  EXPECT_EQ(all.backed, left.backed);
  EXPECT_EQ(all.foreground, left.foreground);
  // Occluder 1 only (the per-sample path): columns 200-259 are seen again.
  const SideCount one = sup.countSeen(line, at(60), at(330), 2, &h);
  const SideCount mid = sup.count(line, at(60), at(259));
  EXPECT_EQ(h, 330 - 260 + 1);
  EXPECT_EQ(one.samples, mid.samples);
  EXPECT_EQ(one.backed, mid.backed);
  EXPECT_EQ(one.background, mid.background);
}

TEST(OccludedCandidates, BadOccluders) {
  const Scene sc;
  Occluders occ = occludersOf({sc.cover}, {320, 240});  // not the ROI's size
  EXPECT_THROW(findCandidates(sc.s, {}, nullptr, &occ), Error);
  occ = occludersOf({sc.cover}, sc.img.size());
  occ.labels.convertTo(occ.labels, CV_16U);
  EXPECT_THROW(findCandidates(sc.s, {}, nullptr, &occ), Error);
  occ = occludersOf(std::vector<Quad>(9, sc.cover), sc.img.size());  // more than 8
  EXPECT_THROW(findCandidates(sc.s, {}, nullptr, &occ), Error);
  FeatureOptions o;
  o.max_hidden_area = 1.5;
  EXPECT_THROW(o.check(), Error);
}

}  // namespace
}  // namespace rovis::features
