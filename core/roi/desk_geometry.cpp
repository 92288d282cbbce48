#include "roi/desk_geometry.h"

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "common/file_storage.h"
#include "common/quad.h"

namespace rovis::roi {

void DeskGeometry::check() const {
  if (marker_id < 0 || marker_id >= 50)
    throw Error(ErrorCode::kBadArgument, "desk marker id must be in [0, 49] (DICT_4X4_50)");
  if (!(marker_size_m > 0) || !std::isfinite(marker_size_m))
    throw Error(ErrorCode::kBadArgument, "desk marker size must be positive");
  if (!(marker_exclusion_scale >= 1.0) || !std::isfinite(marker_exclusion_scale))
    throw Error(ErrorCode::kBadArgument, "marker exclusion scale must be at least 1");
  Quad q;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(desk_corners_uv[i].x) || !std::isfinite(desk_corners_uv[i].y))
      throw Error(ErrorCode::kBadArgument, "desk corners must be finite");
    q[i] = desk_corners_uv[i];
  }
  if (area(orderTopLeftClockwise(q)) < 1e-4)
    throw Error(ErrorCode::kBadArgument, "desk polygon is degenerate (area below 1 cm^2)");
}

DeskGeometry loadDeskGeometry(const std::string& path) {
  cv::FileStorage fs = openForReading(path, "desk geometry");
  DeskGeometry g;
  if (!fs["marker_id"].empty()) g.marker_id = static_cast<int>(fs["marker_id"]);
  if (!fs["marker_size_m"].empty()) g.marker_size_m = static_cast<double>(fs["marker_size_m"]);
  if (!fs["marker_exclusion_scale"].empty())
    g.marker_exclusion_scale = static_cast<double>(fs["marker_exclusion_scale"]);
  if (!fs["desk_corners_uv"].empty()) {
    cv::Mat m;
    fs["desk_corners_uv"] >> m;
    if (m.rows != 4 || m.cols != 2)
      throw Error(ErrorCode::kCorruptFile, path + ": desk_corners_uv must be a 4x2 matrix");
    m.convertTo(m, CV_64F);
    for (int i = 0; i < 4; ++i) g.desk_corners_uv[i] = {m.at<double>(i, 0), m.at<double>(i, 1)};
  }
  try {
    g.check();
  } catch (const Error& e) {
    throw Error(ErrorCode::kCorruptFile, path + ": " + e.what());
  }
  return g;
}

void saveDeskGeometry(const DeskGeometry& g, const std::string& path) {
  cv::FileStorage fs = openForWriting(path, "desk geometry");
  cv::Mat m(4, 2, CV_64F);
  for (int i = 0; i < 4; ++i) m.at<double>(i, 0) = g.desk_corners_uv[i].x, m.at<double>(i, 1) = g.desk_corners_uv[i].y;
  fs << "marker_id" << g.marker_id << "marker_size_m" << g.marker_size_m
     << "marker_exclusion_scale" << g.marker_exclusion_scale << "desk_corners_uv" << m;
}

}  // namespace rovis::roi
