#pragma once
// Boundary segmentation (paper Section III.A): Canny edges with T_L = 0.4 T_H, then the standard
// Hough transform with accumulator threshold T_HG.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "common/image_roi.h"

namespace rovis::segmentation {

struct BoundaryOptions {
  // Open-loop defaults chosen as the paper does, at the reference illumination (500 lx): best
  // on simulated scenes 1-40 over a grid, checked on scenes 101-140; a compromise with time
  // (docs/paper-notes.md).
  double canny_high = 70.0;     // T_H, on the L2 magnitude of the 3x3 Sobel gradient, [0, 255]
  double low_ratio = 0.4;       // T_L = low_ratio * T_H (paper Eq. 3)
  int hough_threshold = 30;     // T_HG, accumulator votes (edge pixels on the line), [0, 100]
  double blur_sigma_px = 1.2;   // Gaussian smoothing before the derivative (Canny's scale sigma)
  double rho_step_px = 1.0;     // Hough accumulator resolution
  double theta_step_deg = 1.0;
  // A Hough maximum within merge_angle_deg of a stronger line and within merge_distance_px of
  // both ends of that line's evidence is the same line (the strongest is kept).
  double merge_angle_deg = 2.5;
  double merge_distance_px = 1.5;
  int max_lines = 120;          // hard cap on lines passed on, strongest first
  // An edge pixel is evidence for a line only if its gradient is within this angle of the
  // line's normal (texture and text crossing a line do not count; cf. LSD's aligned points).
  double alignment_tol_deg = 22.5;
  // A line's evidence must be contiguous: gaps longer than this (rows or columns along the line)
  // split it, and one piece must have more than T_HG pixels.
  int max_gap_px = 8;
  // ... but an edge pixel on the line whose gradient is off the line's normal by more than
  // alignment_tol_deg and at most bridge_tol_deg does not end the run (it counts for nothing):
  // the border is there, its gradient tilted by what touches it (a printed picture running up
  // to the cover's edge: simulated scene 27's 63 px side, aligned over 22 + 23 rows either side
  // of 10 rows tilted by 23-32 degrees, was no line). At most alignment_tol_deg: no bridging.
  // Scenes 1-100 found / false 274 / 11 -> 276 / 10, the dark quick evaluation (closed loop)
  // 130 / 31 -> 131 / 30; seeds 101-200, daylight 1 and the VTK renders unchanged (35 degrees
  // gives the same; a gap of 12 or 16 instead gives 277 / 10 and 278 / 9 on scenes 1-100 but
  // 261 / 25 and 260 / 26 on seeds 101-200 against 262 / 23).
  double bridge_tol_deg = 45.0;
  // A maximum with at most this many votes, or whose own evidence (longest run of unclaimed
  // aligned pixels) is at most this, is no line at any T_HG and claims no pixels; one with more claims its pixels whatever T_HG is,
  // so the lines of a higher T_HG are those of a lower one that have more than T_HG own pixels
  // (what makes the quality surface computable column by column, control/quality_surface.h).
  int min_line_px = 30;
  // At most this many Hough maxima (strongest first) are explained; the rest are no lines. Bounds
  // the time per frame where everything is an edge (T_H near 0); at the defaults a ROI has about
  // 2,000 maxima above T_HG.
  int max_maxima = 4000;
  bool refine_lines = true;     // sub-pixel line fit (line_refinement.h); off = raw Hough lines
  // JPEG keeps the colour (chroma) at half the resolution in each direction (4:2:0, what cameras
  // and OpenCV write): a border whose contrast is colour, a light strip against grey page edges,
  // turns into a ramp twice as wide and loses its Canny edge. With jpeg_chroma (set by whoever
  // decoded the image from JPEG: rovis-cli for JPEG files, demo --jpeg-quality) the chroma is
  // sharpened before the gradients, an unsharp mask of chroma_sharpen_amount at
  // chroma_sharpen_sigma_px (YCrCb, over the ROI); the grey level is left as it is. Scenes 1-100
  // at JPEG quality 90: 269 / 20 -> 279 / 8 found / false, quality 75 263 / 21 -> 266 / 19; the
  // VTK renders 246 / 27 -> 257 / 21 and 239 / 32 -> 250 / 33. On images never JPEG-coded it
  // costs books (scenes 1-40 107 / 2 -> 102 / 7): off by default. The closed loop and the quality
  // surface leave it off (they find the thresholds for soft colour borders themselves; the
  // sharpened chroma's noise misled the controller: VTK at JPEG 90 259 / 21 -> 244 / 30).
  // docs/paper-notes.md, sixteenth session.
  bool jpeg_chroma = false;
  double chroma_sharpen_amount = 1.0;
  double chroma_sharpen_sigma_px = 2.0;

  void check() const;  // throws rovis::Error(kBadArgument)
};

// The image the gradients are taken of: `image` (toWorking's) with its chroma sharpened over the
// ROI and a margin when it is a colour image decoded from JPEG (BoundaryOptions::jpeg_chroma);
// otherwise `image` itself. What segment() and the quality surface (control/quality_surface.h)
// smooth.
cv::Mat edgeImage(const cv::Mat& image, const ImageRoi& roi, const BoundaryOptions& options);

// A Hough line in full-image coordinates, Hesse normal form x cos(theta) + y sin(theta) = rho.
struct Line {
  double rho = 0, theta = 0;  // theta in [0, pi)
  int votes = 0;

  cv::Point2d normal() const { return {std::cos(theta), std::sin(theta)}; }
  cv::Point2d direction() const { return {-std::sin(theta), std::cos(theta)}; }
  cv::Point2d foot() const { return normal() * rho; }
  double distance(const cv::Point2d& p) const { return p.dot(normal()) - rho; }
};

// Intersection of two lines; false when they are (nearly) parallel.
bool intersect(const Line& a, const Line& b, cv::Point2d* p);

struct Segmentation {
  ImageRoi roi;
  cv::Mat smoothed;   // CV_8UC1 or CV_8UC3 as the input, roi.rect-sized, blurred
  // CV_16S 3x3 Sobel derivatives of `smoothed`; for colour, per pixel those of the channel with
  // the most gradient energy around the pixel (see gradients()). What Canny thresholds.
  cv::Mat dx, dy;
  cv::Mat edges;      // CV_8U 0/255, roi.rect-sized, masked by roi.mask
  std::vector<Line> lines;  // strongest first, after merging, sub-pixel, full-image coordinates
  int raw_line_count = 0;   // Hough maxima above T_HG before merging
};

// Grey (CV_8U) or BGR input, full image; the ROI must lie inside it. Colour edges count: a
// lavender cover on a light wooden desk has almost no grey-level step, but a clear colour one.
Segmentation segment(const cv::Mat& image, const ImageRoi& roi, const BoundaryOptions& options);

// The steps of segment(), for the closed loop and the tests.
cv::Mat toGrey(const cv::Mat& image);     // throws rovis::Error(kBadImage)
cv::Mat toWorking(const cv::Mat& image);  // grey stays grey, BGR(A) becomes BGR; or throws
cv::Mat smoothRoi(const cv::Mat& image, const ImageRoi& roi, double sigma);
void gradients(const cv::Mat& smoothed, cv::Mat* dx, cv::Mat* dy);
cv::Mat cannyEdges(const cv::Mat& dx, const cv::Mat& dy, const ImageRoi& roi, double canny_high,
                   double low_ratio);
// True when the gradient (gx, gy) is within `cos_tol` of the unit normal (c, s), either sign.
inline bool aligned(int gx, int gy, double c, double s, double cos_tol) {
  const double dot = gx * c + gy * s;
  return dot * dot >= cos_tol * cos_tol * (static_cast<double>(gx) * gx + static_cast<double>(gy) * gy) &&
         (gx != 0 || gy != 0);
}
// Standard Hough transform (cv::HoughLines, threshold T_HG) on the ROI's edges, then the maxima
// explained away strongest first (LineExplainer); a maximum is a line when more than T_HG of
// its pixels are its own. Lines come back in full-image coordinates, at most max_lines.
std::vector<Line> houghLines(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy,
                             const cv::Point& offset, const BoundaryOptions& options,
                             int* raw_count = nullptr);

}  // namespace rovis::segmentation
