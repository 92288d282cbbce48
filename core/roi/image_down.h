#pragma once
// Which way "down" (the desk's normal, from the camera into the desk) runs in one view's image,
// without a calibration. A book's top is seen with a side face below each side whose outward
// normal in the image points that way (a camera sees the faces turned towards it), and none
// below the others. A camera that looks forward and down at the desk (the rig, a photograph
// taken from a seat) sees "down" point towards the bottom of the image everywhere; one straight
// above the desk sees it point towards the image centre. The desk marker's homography tells the
// two apart and everything between: with the principal point at the image centre, a plane's
// homography fixes the focal length (Zhang's two constraints on the rotation's first two
// columns), and then the desk's normal in the camera frame.
#include <optional>

#include <opencv2/core.hpp>

namespace rovis::roi {

class ImageDown {
 public:
  // Towards the bottom of the image everywhere (a camera that looks forward and down).
  ImageDown() = default;
  // From the desk homography (desk plane metres -> image pixels) of an image of `image` size, in
  // which the desk is seen at pixel `desk_px` (the marker, the ROI's centre: the homography's
  // sign is the one that puts that point in front of the camera).
  // The focal length is the one the homography implies where it implies one between 0.2 and 10
  // image widths, else the image width (a view straight from above implies none: its direction,
  // towards the image centre, does not depend on it). nullopt for a homography that maps the
  // plane to a line or is not finite.
  static std::optional<ImageDown> fromDeskHomography(const cv::Matx33d& image_from_desk,
                                                     const cv::Size& image,
                                                     const cv::Point2d& desk_px);

  // The unit direction of "down" at image pixel `px`.
  cv::Point2d at(const cv::Point2d& px) const;

  // The focal length (pixels) used, and whether the homography implied it; 0 / false for the
  // default.
  double focalPx() const { return f_; }
  bool focalFromHomography() const { return f_implied_; }

 private:
  cv::Vec3d d_{0, 1, 0};  // the desk's downward normal in the camera frame (x right, y down)
  cv::Point2d c_{0, 0};
  double f_ = 0;
  bool f_implied_ = false;
};

}  // namespace rovis::roi
