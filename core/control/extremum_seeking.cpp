#include "control/extremum_seeking.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/error.h"

namespace rovis::control {

QualityProbe::QualityProbe(SurfaceInput input, const QualityOptions& options)
    : in_(std::move(input)), eval_(in_, options), acc_(in_.dx.size()),
      n_max_(options.n_max) {
  if (in_.dx.empty() || in_.dx.type() != CV_16SC1 || in_.dy.size() != in_.dx.size())
    throw Error(ErrorCode::kBadArgument, "quality probe: derivatives must be CV_16S of one size");
  if (!(in_.area > 0)) throw Error(ErrorCode::kBadArgument, "quality probe: empty ROI");
  last_edges_ = cv::Mat::zeros(in_.dx.size(), CV_8U);
}

const QualityProbe::Column& QualityProbe::column(int canny_high) {
  if (canny_high < 0 || canny_high > 255)
    throw Error(ErrorCode::kBadArgument, "quality probe: T_H outside [0, 255]");
  auto it = columns_.find(canny_high);
  if (it == columns_.end()) {
    const cv::Mat edges = surfaceEdges(in_, canny_high);
    acc_.update(last_edges_, edges);
    last_edges_ = edges;
    Column c;
    eval_.column(edges, acc_, 100, &c.y, &c.lines);
    it = columns_.emplace(canny_high, std::move(c)).first;
  }
  return it->second;
}

double QualityProbe::y(int canny_high, int hough) {
  if (hough < 0 || hough > 100) throw Error(ErrorCode::kBadArgument, "quality probe: T_HG outside [0, 100]");
  ++evaluations_;
  return column(canny_high).y[static_cast<size_t>(hough)];
}

int QualityProbe::lines(int canny_high, int hough) {
  if (hough < 0 || hough > 100) throw Error(ErrorCode::kBadArgument, "quality probe: T_HG outside [0, 100]");
  return column(canny_high).lines[static_cast<size_t>(hough)];
}

void ControllerOptions::check() const {
  if (th_min < 0 || th_max > 255 || th_min > th_max || thg_min < 0 || thg_max > 100 || thg_min > thg_max)
    throw Error(ErrorCode::kBadArgument, "controller: threshold ranges must lie in [0, 255] x [0, 100]");
  if (coarse_th_step < 1 || warm_sweep_step < 1 || initial_step < 1 || refine_starts < 1)
    throw Error(ErrorCode::kBadArgument, "controller: steps and refine_starts must be at least 1");
  if (refine_radius < 0 || refine_radius > 32)
    throw Error(ErrorCode::kBadArgument, "controller: refine_radius must be in [0, 32]");
  if (max_evaluations < 1) throw Error(ErrorCode::kBadArgument, "controller: max_evaluations must be at least 1");
  if (!(warm_keep_fraction >= 0 && warm_keep_fraction <= 1))
    throw Error(ErrorCode::kBadArgument, "controller: warm_keep_fraction must be in [0, 1]");
  if (!(floor_gradient_factor >= 0 && floor_gradient_factor <= 100))
    throw Error(ErrorCode::kBadArgument, "controller: floor_gradient_factor must be in [0, 100]");
}

int gradientFloor(const SurfaceInput& in, const ControllerOptions& o) {
  if (!(o.floor_gradient_factor > 0)) return o.th_min;
  std::vector<float> mags;
  mags.reserve(static_cast<size_t>(in.dx.total()));
  for (int y = 0; y < in.dx.rows; ++y) {
    const short* gx = in.dx.ptr<short>(y);
    const short* gy = in.dy.ptr<short>(y);
    const uchar* m = in.mask.empty() ? nullptr : in.mask.ptr<uchar>(y);
    for (int x = 0; x < in.dx.cols; ++x)
      if (!m || m[x]) mags.push_back(std::sqrt(static_cast<float>(gx[x]) * gx[x] + static_cast<float>(gy[x]) * gy[x]));
  }
  double median = 0;
  if (!mags.empty()) {
    std::nth_element(mags.begin(), mags.begin() + static_cast<long>(mags.size() / 2), mags.end());
    median = mags[mags.size() / 2];
  }
  return std::clamp(static_cast<int>(std::lround(o.floor_gradient_factor * median)), o.th_min, o.th_max);
}

ControllerResult seekThresholds(QualityProbe& probe, const std::optional<cv::Point>& warm,
                                const ControllerOptions& options) {
  options.check();
  ControllerOptions o = options;
  o.th_min = gradientFloor(probe.input(), options);
  ControllerResult r;
  r.th_floor = o.th_min;
  // One evaluation is one segmentation at a T_H (Canny and the Hough votes): every T_HG is read
  // from the same accumulator, so the best T_HG for that T_H comes with it.
  struct Best {
    int thg = 0;
    double y = -1;
  };
  std::map<int, Best> profiles;
  auto budget = [&] { return r.evaluations < o.max_evaluations; };
  auto profile = [&](int th) {
    auto it = profiles.find(th);
    if (it != profiles.end()) return it->second;
    ++r.evaluations;
    Best b;
    for (int thg = o.thg_min; thg <= o.thg_max; ++thg) {
      const double v = probe.y(th, thg);
      if (v > b.y) b = {thg, v};  // ties: the lowest T_HG
    }
    profiles[th] = b;
    return b;
  };
  int cur = 0;
  Best bcur;
  auto consider = [&](int th) {
    const Best b = profile(th);
    if (b.y > bcur.y) bcur = b, cur = th;
  };
  auto sweep = [&](int step) {
    for (int t = o.th_min; t <= o.th_max && budget(); t += step) consider(t);
    if (budget()) consider(o.th_max);
  };
  int step = o.initial_step;
  if (warm) {
    // Live video: start where the previous frame ended, and look over the range sparsely in
    // case the light changed a lot.
    cur = std::clamp(warm->x, o.th_min, o.th_max);
    bcur = profile(cur);
    r.path.push_back({cur, bcur.thg});
    const bool steady = o.warm_reference_y > 0 && bcur.y >= o.warm_keep_fraction * o.warm_reference_y;
    if (!steady) sweep(o.warm_sweep_step);
  } else {
    sweep(o.coarse_th_step);
    step = std::max(1, o.coarse_th_step / 2);
  }
  if (r.path.empty() || r.path.back().x != cur) r.path.push_back({cur, bcur.thg});
  const int widest = o.th_max - o.th_min;
  // Pattern search in T_H from a start: a step is taken only for a strict improvement (no
  // wandering along ridges), halved when neither neighbour is better, doubled on a plateau of
  // zeros; it ends when no unit step improves y.
  struct Climb {
    int th = 0;
    Best b;
    bool converged = false;
    std::vector<cv::Point> path;
  };
  auto climb = [&](int th, Best b, int s) {
    Climb c{th, b, false, {}};
    while (s >= 1 && budget()) {
      int best = c.th;
      Best bb = c.b;
      for (int d : {s, -s}) {
        const int t = std::clamp(c.th + d, o.th_min, o.th_max);
        if (t == c.th || !budget()) continue;
        const Best v = profile(t);
        if (v.y > bb.y) bb = v, best = t;
      }
      if (best != c.th) {
        c.th = best;
        c.b = bb;
        c.path.push_back({c.th, c.b.thg});
        continue;
      }
      if (c.b.y <= 0) {
        // Nothing measurable here (too many lines even at the highest T_HG, or none): further out.
        if (s >= widest) break;
        s *= 2;
        continue;
      }
      s /= 2;
    }
    c.converged = s < 1;
    return c;
  };
  // Starts: the best samples so far (highest y first, then lowest T_H).
  std::vector<std::pair<int, Best>> starts(profiles.begin(), profiles.end());
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto& a, const auto& b) { return a.second.y > b.second.y; });
  if (starts.size() > static_cast<size_t>(o.refine_starts)) starts.resize(static_cast<size_t>(o.refine_starts));
  std::optional<Climb> winner;
  for (const auto& [th0, b0] : starts) {
    // Every T_H within refine_radius of the start first: the profile has spikes one or two T_H
    // wide whose neighbours are lower than the next sample, where a climb stops.
    int th = th0;
    Best b = b0;
    for (int d = 1; d <= o.refine_radius && budget(); ++d)
      for (int t : {th0 - d, th0 + d}) {
        if (t < o.th_min || t > o.th_max || !budget()) continue;
        const Best v = profile(t);
        if (v.y > b.y) b = v, th = t;
      }
    Climb c = climb(th, b, o.refine_radius > 0 ? 1 : step);
    if (th != th0) c.path.insert(c.path.begin(), cv::Point(th, b.thg));
    c.path.insert(c.path.begin(), cv::Point(th0, b0.thg));
    if (!winner || c.b.y > winner->b.y) winner = std::move(c);
  }
  for (const auto& p : winner->path)
    if (r.path.back() != p) r.path.push_back(p);
  r.canny_high = winner->th;
  r.hough = winner->b.thg;
  r.y = std::max(0.0, winner->b.y);
  r.converged = winner->converged;
  return r;
}

}  // namespace rovis::control

namespace rovis::control {

ControllerResult tuneThresholds(const cv::Mat& image, const ImageRoi& roi,
                                const segmentation::BoundaryOptions& boundary,
                                const std::optional<cv::Point>& warm_start,
                                const QualityOptions& quality, const ControllerOptions& controller) {
  QualityProbe probe(surfaceInput(image, roi, boundary), quality);
  return seekThresholds(probe, warm_start, controller);
}

}  // namespace rovis::control
