// Scene generation: determinism and the physical rules (on the desk, no overlaps, stable stacks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/quad.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Quad footprint(const DeskObject& o) {
  double hl = 0.5 * o.length_m, hw = 0.5 * o.width_m, yaw = o.yaw_deg * kDeg;
  if (o.kind == ObjectKind::kMug) hl = hw = 0.04 + 0.032, yaw = 0;  // body and handle
  const cv::Point2d ex(std::cos(yaw) * hl, std::sin(yaw) * hl);
  const cv::Point2d ey(-std::sin(yaw) * hw, std::cos(yaw) * hw);
  const cv::Point2d c = o.centre;
  // Clockwise in a y-down sense is irrelevant here: overlapFraction takes any convex order.
  return {c + ex + ey, c - ex + ey, c - ex - ey, c + ex - ey};
}

Quad markerPaper(const DeskLayout& d) {
  const double h = 0.5 * 1.25 * d.marker_size_m;
  const cv::Point2d c = d.marker_centre;
  return {c + cv::Point2d(h, h), c + cv::Point2d(-h, h), c + cv::Point2d(-h, -h),
          c + cv::Point2d(h, -h)};
}

double pointSegment(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.dot(d), 0.0, 1.0);
  return cv::norm(p - (a + t * d));
}

// Euclidean distance between two convex quads (0 when they overlap).
double distance(const Quad& a, const Quad& b) {
  if (overlapFraction(a, b) > 0) return 0.0;
  double d = 1e9;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, pointSegment(a[i], b[j], b[(j + 1) % 4]));
      d = std::min(d, pointSegment(b[i], a[j], a[(j + 1) % 4]));
    }
  return d;
}

bool inside(const cv::Point2d& p, const Quad& q) {
  std::vector<cv::Point2f> poly;
  for (const auto& c : q) poly.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
  return cv::pointPolygonTest(poly, cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)),
                              false) > 0;
}

void expectSame(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const DeskObject &x = a.objects[i], &y = b.objects[i];
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.centre, y.centre);
    EXPECT_EQ(x.yaw_deg, y.yaw_deg);
    EXPECT_EQ(x.length_m, y.length_m);
    EXPECT_EQ(x.width_m, y.width_m);
    EXPECT_EQ(x.height_m, y.height_m);
    EXPECT_EQ(x.base_z, y.base_z);
    EXPECT_EQ(x.rests_on, y.rests_on);
    EXPECT_EQ(x.texture_seed, y.texture_seed);
    EXPECT_EQ(x.title, y.title);
  }
}

TEST(SimScene, SameSeedSameSceneOtherSeedOtherScene) {
  const Scene a = generateScene(42), b = generateScene(42), c = generateScene(43);
  expectSame(a, b);
  ASSERT_FALSE(a.objects.empty());
  ASSERT_FALSE(c.objects.empty());
  EXPECT_NE(a.objects[0].centre, c.objects[0].centre);
  EXPECT_EQ(a.seed, 42u);
}

TEST(SimScene, PhysicalRulesHoldOverManySeeds) {
  SceneOptions opt;
  opt.stack_probability = 0.5;
  int stacked = 0, books = 0, sheets = 0, pens = 0, mugs = 0;
  for (uint64_t seed = 0; seed < 150; ++seed) {
    const Scene s = generateScene(seed, opt);
    const DeskLayout& d = s.desk;
    int n_books = 0;
    for (size_t i = 0; i < s.objects.size(); ++i) {
      const DeskObject& o = s.objects[i];
      const Quad fi = footprint(o);
      for (const auto& p : fi) {
        EXPECT_GE(p.x, d.x_near);
        EXPECT_LE(p.x, d.x_far);
        EXPECT_GE(p.y, d.y_right);
        EXPECT_LE(p.y, d.y_left);
      }
      const double keep = o.kind == ObjectKind::kBook ? 0.03 : 0.01;
      EXPECT_GE(distance(fi, markerPaper(d)), keep - 1e-9) << "seed " << seed << " #" << i;
      if (o.kind == ObjectKind::kBook) {
        ++n_books;
        EXPECT_EQ(o.id, static_cast<int>(i)) << "books come first, id = index";
        EXPECT_GE(o.length_m, 0.17);
        EXPECT_LE(o.length_m, 0.32);
        EXPECT_GE(o.width_m, 0.11);
        EXPECT_LE(o.width_m, std::min(0.24, o.length_m));
        EXPECT_GE(o.height_m, 0.012);
        EXPECT_LE(o.height_m, 0.06);
        EXPECT_GE(o.yaw_deg, 0.0);
        EXPECT_LT(o.yaw_deg, 180.0);
        EXPECT_FALSE(o.title.empty());
      } else {
        EXPECT_EQ(o.rests_on, -1);
        EXPECT_EQ(o.base_z, d.top_z);
      }
      if (o.rests_on >= 0) {
        ++stacked;
        const DeskObject& lo = s.objects[o.rests_on];
        ASSERT_EQ(lo.kind, ObjectKind::kBook);
        EXPECT_EQ(o.base_z, lo.base_z + lo.height_m) << "rests on the lower book's top";
        EXPECT_TRUE(inside(o.centre, footprint(lo))) << "centre over the lower book";
        EXPECT_LE(overlapFraction(footprint(lo), fi), 0.35 + 1e-6);
      } else if (o.kind == ObjectKind::kBook) {
        EXPECT_EQ(o.base_z, d.top_z);
      }
      for (size_t j = 0; j < i; ++j) {
        const DeskObject& other = s.objects[j];
        if (o.rests_on == static_cast<int>(j) || other.rests_on == static_cast<int>(i)) continue;
        const double gap =
            o.kind == ObjectKind::kBook && other.kind == ObjectKind::kBook ? 0.01 : 0.005;
        EXPECT_GE(distance(fi, footprint(other)), gap - 1e-9)
            << "seed " << seed << ": objects " << i << " and " << j << " too close";
      }
      sheets += o.kind == ObjectKind::kSheet;
      pens += o.kind == ObjectKind::kPen;
      mugs += o.kind == ObjectKind::kMug;
    }
    EXPECT_GE(n_books, opt.min_books);
    EXPECT_LE(n_books, opt.max_books);
    books += n_books;
  }
  // The generator really produces the variety the bench needs.
  EXPECT_GT(stacked, 20);
  EXPECT_GT(books, 300);
  EXPECT_GT(sheets, 50);
  EXPECT_GT(pens, 50);
  EXPECT_GT(mugs, 30);
}

TEST(SimScene, OptionsAreHonoured) {
  SceneOptions opt;
  opt.min_books = opt.max_books = 3;
  opt.stack_probability = 0;
  opt.max_sheets = opt.max_pens = 0;
  opt.mug_probability = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const Scene s = generateScene(seed, opt);
    ASSERT_EQ(s.objects.size(), 3u);
    for (const auto& o : s.objects) {
      EXPECT_EQ(o.kind, ObjectKind::kBook);
      EXPECT_EQ(o.rests_on, -1);
    }
  }
}

TEST(SimScene, BadOptionsThrow) {
  SceneOptions opt;
  opt.min_books = 4;
  opt.max_books = 2;
  EXPECT_THROW(generateScene(1, opt), Error);
  opt = {};
  opt.stack_probability = 1.5;
  EXPECT_THROW(opt.check(), Error);
  opt = {};
  opt.desk.x_far = opt.desk.x_near;
  EXPECT_THROW(opt.check(), Error);
  // Twenty large books do not fit on the desk: an actionable error, not a hang.
  opt = {};
  opt.min_books = opt.max_books = 20;
  try {
    generateScene(1, opt);
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadArgument);
    EXPECT_NE(std::string(e.what()).find("min_books"), std::string::npos);
  }
}

}  // namespace
}  // namespace rovis::sim
