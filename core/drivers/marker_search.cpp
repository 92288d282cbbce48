#include "drivers/marker_search.h"

#include <cmath>

#include "common/error.h"

namespace rovis::drivers {

void MarkerSearchOptions::check() const {
  if (pattern.empty()) throw Error(ErrorCode::kBadArgument, "MarkerSearch: empty pattern");
  for (const auto& p : pattern)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw Error(ErrorCode::kBadArgument, "MarkerSearch: pattern poses must be finite");
  if (lost_frames < 1) throw Error(ErrorCode::kBadArgument, "MarkerSearch: lost_frames must be >= 1");
  if (!(std::isfinite(dwell_s) && dwell_s >= 0))
    throw Error(ErrorCode::kBadArgument, "MarkerSearch: dwell_s must be >= 0");
}

MarkerSearch::MarkerSearch(const MarkerSearchOptions& options) : o_(options) { o_.check(); }

void MarkerSearch::reset() {
  searching_ = false;
  misses_ = 0;
  index_ = -1;
  arrived_s_.reset();
}

std::optional<cv::Point2d> MarkerSearch::update(bool marker_seen, const PanTiltState& head,
                                                double now_s) {
  if (marker_seen) {
    misses_ = 0;
    if (searching_) {
      searching_ = false;
      arrived_s_.reset();
    }
    return std::nullopt;  // hold where it is seen
  }
  ++misses_;
  if (!searching_) {
    if (misses_ < o_.lost_frames) return std::nullopt;
    searching_ = true;
    index_ = 0;
    arrived_s_.reset();
    return o_.pattern[0];
  }
  return step(head, now_s);
}

std::optional<cv::Point2d> MarkerSearch::tick(const PanTiltState& head, double now_s) {
  if (!searching_) return std::nullopt;
  return step(head, now_s);
}

std::optional<cv::Point2d> MarkerSearch::step(const PanTiltState& head, double now_s) {
  if (head.moving) {
    arrived_s_.reset();
    return std::nullopt;
  }
  if (!arrived_s_) {
    arrived_s_ = now_s;
    return std::nullopt;
  }
  if (now_s - *arrived_s_ < o_.dwell_s) return std::nullopt;
  index_ = (index_ + 1) % static_cast<int>(o_.pattern.size());
  arrived_s_.reset();
  return o_.pattern[index_];
}

}  // namespace rovis::drivers
