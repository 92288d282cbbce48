#pragma once
// Region of interest from the desk marker (paper Section II): an ArUco marker on the left side of
// the desk, whose four corners give the homography from the desk plane to the image, so that the
// known desk polygon can be drawn into the image. An explicit rectangle overrides it.
#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "common/image_roi.h"
#include "roi/desk_geometry.h"

namespace rovis::roi {

struct MarkerDetection {
  int id = -1;
  std::array<cv::Point2d, 4> corners;  // ArUco order: pattern top-left, then clockwise
};

// Finds the marker with the given id (DICT_4X4_50), corners refined to sub-pixel; nullopt when it
// is not in view.
std::optional<MarkerDetection> detectMarker(const cv::Mat& grey, int marker_id);

// Where the marker seen in the left view lies in the right view (delivered pixels of each): its
// pose from the left corners alone (a square of side side_m, the left camera's intrinsics from
// P_L), projected with P_R. nullopt where that pose cannot be had or projects behind the right
// camera.
std::optional<std::array<cv::Point2d, 4>> markerInRightView(const MarkerDetection& left,
                                                            const camera::StereoCalibration& calib,
                                                            double side_m);

// detectMarker in a window around `expected` (corners in this image, a few pixels off at most)
// at full resolution: the window that detectMarker's own second pass looks in, grown by 4 px,
// so that the half-resolution search of the whole image is saved; that search where the marker
// is not found in the window.
std::optional<MarkerDetection> detectMarkerNear(const cv::Mat& grey, int marker_id,
                                                const std::array<cv::Point2d, 4>& expected);

// The desk polygon in the image (may extend beyond the image).
std::array<cv::Point2d, 4> deskPolygon(const MarkerDetection& m, const DeskGeometry& g);

// ROI: bounding rectangle of the desk polygon grown by margin_px + 3 % of its diagonal, clipped to the image, with a
// mask of that polygon minus the marker's exclusion square. Throws rovis::Error(kNotFound) when
// the desk does not overlap the image.
ImageRoi deskRoi(const MarkerDetection& m, const DeskGeometry& g, const cv::Size& image_size,
                 double margin_px);

// A convex polygon (image pixels, either orientation) grown by margin_px plus
// margin_of_diagonal times its diagonal, as a rectangle clipped to the image with the polygon's
// mask. Throws rovis::Error(kNotFound) when it does not overlap the image.
ImageRoi polygonRoi(const std::vector<cv::Point2d>& polygon, const cv::Size& image_size,
                    double margin_px, double margin_of_diagonal);

// A user-given rectangle; throws rovis::Error(kBadArgument) unless it lies inside the image and
// is at least 16x16 pixels.
ImageRoi explicitRoi(const cv::Rect& rect, const cv::Size& image_size);

}  // namespace rovis::roi
