#pragma once
// Searching for the desk marker with the pan-tilt head (the ROI stage needs it in view):
// after the marker has been missed in `lost_frames` consecutive processed frames, the head steps
// through a fixed pattern of poses, waiting `dwell_s` at each one after it has stopped (so that
// a frame taken there is processed), until a frame sees the marker again; then it holds there.
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "drivers/pan_tilt.h"

namespace rovis::drivers {

struct MarkerSearchOptions {
  // (pan, tilt) in degrees, visited in order and then again from the first. The default starts
  // at the home pose looking at the desk and widens around it.
  std::vector<cv::Point2d> pattern{{0, -50},  {25, -50}, {-25, -50}, {0, -38},  {30, -38},
                                   {-30, -38}, {0, -62}, {30, -62},  {-30, -62}, {50, -45},
                                   {-50, -45}};
  int lost_frames = 2;   // consecutive misses before a search starts
  double dwell_s = 0.8;  // at each pose after the head has stopped; covers camera + chain latency
  void check() const;    // throws rovis::Error(kBadArgument)
};

class MarkerSearch {
 public:
  explicit MarkerSearch(const MarkerSearchOptions& options = {});

  // One processed frame: whether the marker was seen, the head's state and the time now.
  // Returns a new target for the head when it should move.
  std::optional<cv::Point2d> update(bool marker_seen, const PanTiltState& head, double now_s);
  // Time passing without a processed frame (e.g. the head is still moving): may advance the
  // pattern once the dwell at the current pose has passed.
  std::optional<cv::Point2d> tick(const PanTiltState& head, double now_s);

  bool searching() const { return searching_; }
  int waypoint() const { return index_; }  // index in the pattern of the current target
  void reset();

 private:
  std::optional<cv::Point2d> step(const PanTiltState& head, double now_s);

  MarkerSearchOptions o_;
  bool searching_ = false;
  int misses_ = 0;
  int index_ = -1;
  std::optional<double> arrived_s_;
};

}  // namespace rovis::drivers
