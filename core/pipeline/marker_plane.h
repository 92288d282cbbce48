#pragma once
// The desk plane from the marker seen in both views (ChainOptions::correlate_marker_clipped,
// correlate_marker_plane): the plane through its four triangulated corners, or, where the
// marker is over-exposed in either view (or always, with correlate_marker_plane), the plane that
// correlates its whole interior between the views (stereo/cover_plane.h, refineCoverPlane, with
// ChainOptions::cover_plane; its `enabled` switch is for the books only),
// the corners' plane where that fails.
#include <optional>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "pipeline/recognition_chain.h"
#include "stereo/book_stereo.h"

namespace rovis::pipeline {

// l, r: the views' results (their markers, working pixels of calib); grey_L, grey_R: the same
// views in grey. nullopt without the marker in both views or when a corner does not
// triangulate in front of the cameras within 3 px.
std::optional<stereo::Plane> markerDeskPlane(const ViewResult& l, const ViewResult& r,
                                             const camera::StereoCalibration& calib,
                                             const cv::Mat& grey_L, const cv::Mat& grey_R,
                                             const ChainOptions& o);

}  // namespace rovis::pipeline
