#pragma once
// A book's outline in an image: four corners, first the top-left one, then clockwise as seen on
// screen (image y grows downwards), as the paper's convention "the first corner is top-left".
#include <algorithm>
#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace rovis {

using Quad = std::array<cv::Point2d, 4>;

// Reorders four corners of a convex quadrilateral: clockwise on screen around their centroid,
// starting at the corner with the smallest x + y (the top-left one). Ties (a quad rotated by
// exactly 45 degrees) go to the corner with the smaller y.
Quad orderTopLeftClockwise(const Quad& corners);

// The cyclic shift s such that out[i] = in[(i + s) % 4] reorders `in` like orderTopLeftClockwise;
// useful to carry the same reordering over to data attached to the corners.
int topLeftShift(const Quad& clockwise_corners);

// Signed area (positive for clockwise on screen), and the plain area.
double signedArea(const Quad& q);
inline double area(const Quad& q) { return std::abs(signedArea(q)); }

bool isConvex(const Quad& q);

// A quad as the point lists the calibration's (un)distort functions take, and back (v has 4).
inline std::vector<cv::Point2d> toVec(const Quad& q) { return {q.begin(), q.end()}; }
inline Quad toQuad(const std::vector<cv::Point2d>& v) { return {v[0], v[1], v[2], v[3]}; }

// Whether p lies inside the convex quad q (either orientation) or within `margin` of it.
bool insideQuad(const Quad& q, const cv::Point2d& p, double margin = 0.0);

// The same for a convex polygon of any number of corners (false for fewer than 3).
bool insideConvex(const std::vector<cv::Point2d>& polygon, const cv::Point2d& p, double margin = 0.0);

// Whether every corner of `inner` does (insideQuad).
bool quadInside(const Quad& inner, const Quad& outer, double margin = 0.0);

// Intersection of the diagonals P1P3 and P2P4 (the paper's object origin, in 2D).
cv::Point2d diagonalIntersection(const Quad& q);

// Fraction of `inner`'s area that lies inside `outer` (both convex), in [0, 1].
double overlapFraction(const Quad& inner, const Quad& outer);

// Fraction of the smaller of the two quads that the larger one covers.
double smallerOverlap(const Quad& a, const Quad& b);

// Largest corner distance after the best cyclic alignment of b to a.
double maxCornerDistance(const Quad& a, const Quad& b, int* best_shift = nullptr);

// Mean of the four corners. maxCornerDistance(a, b) >= |cornerMean(a) - cornerMean(b)| (under
// every alignment the corner differences average to the difference of the means), so quads
// whose means are d apart cannot have all corners within d: a cheap test before
// maxCornerDistance.
inline cv::Point2d cornerMean(const Quad& q) { return (q[0] + q[1] + q[2] + q[3]) * 0.25; }

// The corners' bounding box (a cheap prefilter before the polygon tests).
inline cv::Rect2d quadBounds(const Quad& q) {
  const double x0 = std::min({q[0].x, q[1].x, q[2].x, q[3].x}),
               y0 = std::min({q[0].y, q[1].y, q[2].y, q[3].y});
  const double x1 = std::max({q[0].x, q[1].x, q[2].x, q[3].x}),
               y1 = std::max({q[0].y, q[1].y, q[2].y, q[3].y});
  return {x0, y0, x1 - x0, y1 - y0};
}

// The unit normal of side k (corners k, k + 1) of the convex quad q, pointing out of q.
cv::Point2d outwardNormal(const Quad& q, int k);

// How far q extends across its side k: from that side's midpoint to the opposite side's, along
// outwardNormal(q, k).
double extentAcross(const Quad& q, int k);

// The point at (fu, fw) in [0, 1]^2 of a four-cornered shape's bilinear parametrisation
// (fu along corner 0 -> 1, fw along 0 -> 3): for a Quad, or a book's corners in 3D.
template <class P>
P bilinearPoint(const std::array<P, 4>& c, double fu, double fw) {
  return (1 - fw) * ((1 - fu) * c[0] + fu * c[1]) + fw * ((1 - fu) * c[3] + fu * c[2]);
}

// Homogeneous image line through a and b, and where two such lines meet (false: parallel).
cv::Vec3d lineThrough(const cv::Point2d& a, const cv::Point2d& b);
bool meetLines(const cv::Vec3d& l1, const cv::Vec3d& l2, cv::Point2d* p);

// q with side k (corners k, k + 1) moved onto `line`: its corners become the line's
// intersections with the neighbouring sides. False when a neighbour is parallel to the line.
bool replaceSide(const Quad& q, int k, const cv::Vec3d& line, Quad* out);

}  // namespace rovis
