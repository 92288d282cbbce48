#pragma once
// The paper's object reference frame (Section III.D, Fig. 7, Eq. 9) from a book's four 3D corners
// P1..P4 (P1 = top-left in the left image, then clockwise):
//   origin  intersection of the diagonals P1P3 and P2P4 (midpoint of their closest points, since
//           triangulated diagonals are in general skew),
//   x axis  parallel to P2P3, y axis parallel to P1P2, z = x cross y; for measured corners
//           (no exact rectangle) z is the normal of both side pairs and x, in that plane, the
//           length-weighted mean of the P2P3 pair's direction and the P1P2 pair's turned by -90
//           degrees (docs/paper-notes.md: one corner off turns a short side most),
//   angles  Z-Y-X Euler angles of R = Rz(Psi) Ry(Theta) Rx(Phi), R's columns being x, y, z in
//           world coordinates; Phi, Theta, Psi are the rotations about x, y and z.
#include <array>

#include <opencv2/core.hpp>

namespace rovis {

using Corners3 = std::array<cv::Vec3d, 4>;

struct ObjectFrame {
  cv::Vec3d origin;   // world metres
  cv::Matx33d R;      // world_from_object rotation
  double phi_deg = 0, theta_deg = 0, psi_deg = 0;
  double width_m = 0;   // mean length of P1P2 and P4P3
  double height_m = 0;  // mean length of P2P3 and P1P4
};

ObjectFrame objectFrame(const Corners3& P);

// Smallest absolute difference of two angles in degrees when angles that differ by `period`
// (180 for a rectangle's yaw) are the same.
double angleDifferenceDeg(double a, double b, double period = 360.0);

}  // namespace rovis
