#include "pipeline/level_surfaces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace rovis::pipeline {

namespace {

// The middle 70 % of an outline's interior on a 15 x 15 grid.
std::vector<cv::Point2d> interiorGrid(const Quad& q) {
  std::vector<cv::Point2d> pts;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) pts.push_back(bilinearPoint(q, 0.15 + 0.05 * i, 0.15 + 0.05 * j));
  return pts;
}

}  // namespace

std::optional<double> interiorHeight(const stereo::HeightMap& map, const Quad& q) {
  std::vector<float> h = map.heightsAt(interiorGrid(q));
  h.erase(std::remove_if(h.begin(), h.end(), [](float x) { return x != x; }), h.end());
  if (h.size() < 20) return std::nullopt;
  std::nth_element(h.begin(), h.begin() + static_cast<long>(h.size() / 2), h.end());
  return h[h.size() / 2];
}

double interiorBelow(const stereo::HeightMap& map, const Quad& q, double top,
                     double drop_fraction, double min_drop_m) {
  const double below = top - std::max(drop_fraction * top, min_drop_m);
  int seen = 0, lower = 0;
  for (const float x : map.heightsAt(interiorGrid(q))) {
    if (x != x) continue;
    ++seen;
    if (x < below) ++lower;
  }
  return seen >= 20 ? static_cast<double>(lower) / seen : NAN;
}

namespace {

// Fraction of `h[begin, end)` within tol of `top` (NaN: no height, not counted); NaN when fewer
// than 10 have one.
double levelFraction(const std::vector<float>& h, size_t begin, size_t end, double top, double tol) {
  int seen = 0, level = 0;
  for (size_t i = begin; i < end; ++i) {
    if (h[i] != h[i]) continue;
    ++seen;
    if (std::abs(h[i] - top) < tol) ++level;
  }
  return seen >= 10 ? static_cast<double>(level) / seen : NAN;
}

}  // namespace

double surfaceBeyond(const stereo::HeightMap& map, const Quad& q, double tol_m, double start_px) {
  const std::optional<double> top = interiorHeight(map, q);
  if (!top) return 0.0;
  // Each side's strip every 5 % of its length and every 2 px outwards.
  std::vector<cv::Point2d> pts;
  std::array<size_t, 5> side_start{};
  for (int k = 0; k < 4; ++k) {
    side_start[k] = pts.size();
    const cv::Point2d a = q[k], d = q[(k + 1) % 4] - a;
    const cv::Point2d n = outwardNormal(q, k);
    const double reach = std::max(start_px + 2.0, 0.25 * extentAcross(q, k));
    for (int i = 0; i < 15; ++i)
      for (double off = start_px; off <= reach; off += 2.0) pts.push_back(a + d * (0.15 + 0.05 * i) + n * off);
  }
  side_start[4] = pts.size();
  const std::vector<float> h = map.heightsAt(pts);
  double most = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double f = levelFraction(h, side_start[k], side_start[k + 1], *top, tol_m);
    if (f == f) most = std::max(most, f);
  }
  return most;
}

LevelBand bandAtLevel(const stereo::HeightMap& map, const Quad& inner, const Quad& outer, int side,
                      double top, double tol_m) {
  int shift = 0;
  maxCornerDistance(inner, outer, &shift);  // the cyclic correspondence of the corners
  const cv::Point2d a0 = inner[side], a1 = inner[(side + 1) % 4];
  const cv::Point2d b0 = outer[(side + shift) % 4], b1 = outer[(side + 1 + shift) % 4];
  LevelBand band;
  band.width_px = 0.5 * (cv::norm(b0 - a0) + cv::norm(b1 - a1));
  std::vector<cv::Point2d> pts;
  for (int i = 0; i < 15; ++i) {
    const double t = 0.15 + 0.05 * i;
    const cv::Point2d a = a0 + (a1 - a0) * t, b = b0 + (b1 - b0) * t;
    for (const double across : {0.3, 0.5, 0.7}) pts.push_back(a + (b - a) * across);
  }
  band.level = levelFraction(map.heightsAt(pts), 0, pts.size(), top, tol_m);
  return band;
}

}  // namespace rovis::pipeline
