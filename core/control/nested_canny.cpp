#include "control/nested_canny.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/error.h"

namespace rovis::control {

namespace {

// cv::Canny's integer thresholds for the L2 magnitude (its squared-magnitude comparison): the
// thresholds ordered, capped at 32767, squared when positive, floored.
void integerThresholds(double low, double high, int* lo, int* hi) {
  if (low > high) std::swap(low, high);
  low = std::min(32767.0, low);
  high = std::min(32767.0, high);
  if (low > 0) low *= low;
  if (high > 0) high *= high;
  *lo = static_cast<int>(std::floor(low));
  *hi = static_cast<int>(std::floor(high));
}

// Union-find over the candidate pixels with, per root, whether its component holds a pixel above
// the current T_H (is "on") and the list of its pixels that have no level yet (the off ones').
class Components {
 public:
  explicit Components(size_t n) : parent_(n, -1), size_(n, 0), next_(n, -1), head_(n, -1), tail_(n, -1), on_(n, 0) {}

  bool present(int p) const { return parent_[static_cast<size_t>(p)] >= 0; }

  void add(int p) {
    const size_t u = static_cast<size_t>(p);
    parent_[u] = p;
    size_[u] = 1;
    head_[u] = tail_[u] = p;
  }

  int find(int p) {
    while (parent_[static_cast<size_t>(p)] != p) {
      const size_t u = static_cast<size_t>(p);
      parent_[u] = parent_[static_cast<size_t>(parent_[u])];
      p = parent_[u];
    }
    return p;
  }

  // Joins the components of a and b; a component that joins an "on" one gets its level.
  void join(int a, int b, int level, std::vector<int>* levels) {
    int ra = find(a), rb = find(b);
    if (ra == rb) return;
    if (size_[static_cast<size_t>(ra)] < size_[static_cast<size_t>(rb)]) std::swap(ra, rb);
    const size_t A = static_cast<size_t>(ra), B = static_cast<size_t>(rb);
    if (on_[A] != on_[B]) {
      settle(on_[A] ? rb : ra, level, levels);
      on_[A] = 1;
    } else if (!on_[A] && head_[B] >= 0) {  // both off: one pending list
      if (head_[A] < 0) {
        head_[A] = head_[B];
      } else {
        next_[static_cast<size_t>(tail_[A])] = head_[B];
      }
      tail_[A] = tail_[B];
    }
    head_[B] = tail_[B] = -1;
    parent_[B] = ra;
    size_[A] += size_[B];
  }

  // p's component holds a pixel above T_H at this level.
  void switchOn(int p, int level, std::vector<int>* levels) {
    const int r = find(p);
    if (on_[static_cast<size_t>(r)]) return;
    settle(r, level, levels);
    on_[static_cast<size_t>(r)] = 1;
  }

 private:
  // Every pending pixel of root r gets the level; the list empties.
  void settle(int r, int level, std::vector<int>* levels) {
    const size_t R = static_cast<size_t>(r);
    for (int p = head_[R]; p >= 0; p = next_[static_cast<size_t>(p)]) (*levels)[static_cast<size_t>(p)] = level;
    head_[R] = tail_[R] = -1;
  }

  std::vector<int> parent_, size_, next_, head_, tail_;
  std::vector<uint8_t> on_;
};

}  // namespace

NestedCanny::NestedCanny(const cv::Mat& dx, const cv::Mat& dy, const cv::Mat& mask, double low_ratio,
                         const std::vector<int>& highs) {
  if (dx.empty() || dx.type() != CV_16SC1 || dy.type() != CV_16SC1 || dy.size() != dx.size())
    throw Error(ErrorCode::kBadArgument, "nested Canny: derivatives must be CV_16SC1 of one size");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != dx.size()))
    throw Error(ErrorCode::kBadArgument, "nested Canny: the mask must be CV_8UC1 of the derivatives' size");
  if (highs.empty() || !std::is_sorted(highs.begin(), highs.end()))
    throw Error(ErrorCode::kBadArgument, "nested Canny: the thresholds must be a non-empty ascending list");
  size_ = dx.size();
  const int W = dx.cols, H = dx.rows;
  const size_t N = static_cast<size_t>(W) * H;
  const int levels_n = static_cast<int>(highs.size());
  std::vector<int> lo(highs.size()), hi(highs.size());
  for (size_t i = 0; i < highs.size(); ++i) integerThresholds(low_ratio * highs[i], highs[i], &lo[i], &hi[i]);
  if (!std::is_sorted(lo.begin(), lo.end()) || !std::is_sorted(hi.begin(), hi.end()))
    throw Error(ErrorCode::kBadArgument, "nested Canny: the low ratio must not be negative");

  // Squared magnitudes with a zero border (cv::Canny's padding of the magnitude rows).
  const int S = W + 2;
  std::vector<int> mag(static_cast<size_t>(S) * (H + 2), 0);
  for (int y = 0; y < H; ++y) {
    const short* gx = dx.ptr<short>(y);
    const short* gy = dy.ptr<short>(y);
    int* m = &mag[static_cast<size_t>(y + 1) * S + 1];
    for (int x = 0; x < W; ++x) m[x] = int(gx[x]) * gx[x] + int(gy[x]) * gy[x];
  }
  // Non-maximum suppression (cv::Canny's: the gradient direction quantised by tan 22.5 degrees in
  // 15-bit fixed point, strict against one neighbour and not the other). A pixel that survives
  // enters the candidates at the highest T_H whose T_L its magnitude exceeds, and is strong up to
  // the highest T_H it exceeds.
  const int kShift = 15;
  const int kTg22 = static_cast<int>(0.4142135623730950488016887242097 * (1 << kShift) + 0.5);
  std::vector<std::vector<int>> entering(highs.size()), strong(highs.size());
  for (int y = 0; y < H; ++y) {
    const short* gx = dx.ptr<short>(y);
    const short* gy = dy.ptr<short>(y);
    const int* mp = &mag[static_cast<size_t>(y) * S + 1];
    const int* ma = mp + S;
    const int* mn = ma + S;
    for (int x = 0; x < W; ++x) {
      const int m = ma[x];
      if (m <= lo[0]) continue;
      const int xs = gx[x], ys = gy[x];
      const int ax = std::abs(xs);
      const int ay = std::abs(ys) << kShift;
      const int tg22x = ax * kTg22;
      bool peak;
      if (ay < tg22x) {
        peak = m > ma[x - 1] && m >= ma[x + 1];
      } else {
        const int tg67x = tg22x + (ax << (kShift + 1));
        if (ay > tg67x) {
          peak = m > mp[x] && m >= mn[x];
        } else {
          const int s = (xs ^ ys) < 0 ? -1 : 1;
          peak = m > mp[x - s] && m > mn[x + s];
        }
      }
      if (!peak) continue;
      const int p = y * W + x;
      // Highest i with m > lo[i] (lo ascending; m > lo[0] here), and with m > hi[i].
      const int e = static_cast<int>(std::lower_bound(lo.begin(), lo.end(), m) - lo.begin()) - 1;
      const int s = static_cast<int>(std::lower_bound(hi.begin(), hi.end(), m) - hi.begin()) - 1;
      entering[static_cast<size_t>(e)].push_back(p);
      if (s >= 0) strong[static_cast<size_t>(s)].push_back(p);
    }
  }
  // Hysteresis for all T_H at once, from the highest down: the candidates only grow, components
  // only merge, and a component once on stays on.
  std::vector<int> level(N, -1);
  Components c(N);
  for (int i = levels_n - 1; i >= 0; --i) {
    for (const int p : entering[static_cast<size_t>(i)]) {
      c.add(p);
      const int x = p % W, y = p / W;
      for (int dy8 = -1; dy8 <= 1; ++dy8)
        for (int dx8 = -1; dx8 <= 1; ++dx8) {
          if (dx8 == 0 && dy8 == 0) continue;
          const int xx = x + dx8, yy = y + dy8;
          if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
          const int q = yy * W + xx;
          if (c.present(q)) c.join(p, q, i, &level);
        }
    }
    for (const int p : strong[static_cast<size_t>(i)]) c.switchOn(p, i, &level);
  }
  // Edge pixels inside the mask, by level (counting sort; offsets ascending within a level).
  std::vector<size_t> count(highs.size() + 1, 0);
  for (int y = 0; y < H; ++y) {
    const uchar* k = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < W; ++x) {
      const int l = level[static_cast<size_t>(y) * W + x];
      if (l >= 0 && (!k || k[x])) ++count[static_cast<size_t>(l) + 1];
    }
  }
  start_.assign(highs.size() + 1, 0);
  for (size_t i = 1; i <= highs.size(); ++i) start_[i] = start_[i - 1] + count[i];
  order_.resize(start_.back());
  std::vector<size_t> fill(start_.begin(), start_.end() - 1);
  for (int y = 0; y < H; ++y) {
    const uchar* k = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < W; ++x) {
      const int l = level[static_cast<size_t>(y) * W + x];
      if (l >= 0 && (!k || k[x])) order_[fill[static_cast<size_t>(l)]++] = y * W + x;
    }
  }
}

void NestedCanny::edges(size_t i, cv::Mat* out) const {
  if (i >= count()) throw Error(ErrorCode::kBadArgument, "nested Canny: threshold index out of range");
  if (!out->isContinuous()) out->release();
  out->create(size_, CV_8UC1);
  out->setTo(0);
  uchar* d = out->ptr<uchar>(0);  // continuous: created here
  for (size_t k = start_[i]; k < order_.size(); ++k) d[order_[k]] = 255;
}

}  // namespace rovis::control
