#pragma once
// Sub-pixel book corners. Hough lines are quantised (1 px in rho, 1 degree in theta: up to 2 px
// at the end of a 250 px border), which at a desk 1 m away is centimetres in depth. Each side is
// re-measured from the image: along the side, the gradient maximum across it is located to a
// fraction of a pixel, a robust line is fitted to those points, and the corners become the
// intersections of the fitted sides.
#include <opencv2/core.hpp>

#include "common/quad.h"

namespace rovis::features {

struct RefineOptions {
  double search_px = 3.0;     // search for the edge this far either side of the Hough side
  double end_margin = 0.12;   // ignore this fraction of the side at each end (corners, occluders)
  double max_shift_px = 4.0;  // a refined corner further than this from its Hough corner is
                              // rejected and the Hough corner kept
  int min_points = 8;         // fewer edge samples on a side: keep the Hough side
  void check() const;
};

// `image` is the (smoothed) grey image the corners refer to, with its top-left pixel at `offset`
// in the corners' coordinates (a ROI crop). Returns the refined quad, same corner order.
Quad refineCorners(const cv::Mat& image, const cv::Point& offset, const Quad& corners,
                   const RefineOptions& options);

}  // namespace rovis::features
