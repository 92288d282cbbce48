#pragma once
// Where the desk is relative to its marker (paper Section II: "the image ROI is set by knowing the
// geometry of the library desk and the position of the marker on it").
#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace rovis::roi {

struct DeskGeometry {
  int marker_id = 0;             // ArUco id, dictionary DICT_4X4_50
  double marker_size_m = 0.08;   // side of the black marker square, metres
  // Desk top corners in the marker's plane frame, metres: origin at the marker's corner 0
  // (ArUco's top-left corner of the pattern), u along corner 0 -> corner 1, v along
  // corner 0 -> corner 3. Any order; the defaults match the simulated desk.
  std::array<cv::Point2d, 4> desk_corners_uv{
      {{-0.03, -0.41}, {0.87, -0.41}, {0.87, 0.19}, {-0.03, 0.19}}};
  // The marker and the paper it is printed on are cut out of the ROI: a square of this many
  // marker sides around the marker's centre. Just the paper (the simulator's is 1.25 sides):
  // a wider square cuts into books lying next to it, whose tops the view shifts over it (at
  // 1.8, simulated scenes 1-100 lost one book so; the paper's own border is a flat sheet that
  // the stereo tests reject like any other).
  double marker_exclusion_scale = 1.3;

  // Throws rovis::Error(kBadArgument) on a non-positive size or a degenerate desk polygon.
  void check() const;
};

// OpenCV FileStorage (YAML/XML) with keys marker_id, marker_size_m, desk_corners_uv (4x2),
// marker_exclusion_scale. Missing keys keep their defaults; throws rovis::Error on a missing
// or unparsable file.
DeskGeometry loadDeskGeometry(const std::string& path);
void saveDeskGeometry(const DeskGeometry& g, const std::string& path);

}  // namespace rovis::roi
