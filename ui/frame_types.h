#pragma once
// Value types that cross threads by queued signals (and the newest-frame-wins mailbox).
// Image data inside them is shared (cv::Mat, std::shared_ptr<const ...>) and never written
// after the object is handed on: copies are cheap and safe to read in any thread.
#include <memory>
#include <string>
#include <vector>

#include <QMetaType>
#include <opencv2/core.hpp>

#include "control/quality_surface.h"
#include "drivers/pan_tilt.h"
#include "drivers/stereo_camera.h"
#include "pipeline/recognition_chain.h"

namespace rovis::ui {

// What the closed loop did on one frame.
struct ControllerInfo {
  bool ran = false;
  double y = 0;
  int evaluations = 0;
  bool converged = false;
  std::vector<cv::Point> path;  // (T_H, T_HG), start to end
};

// One stereo pair after the chain.
struct ProcessedFrame {
  drivers::StereoFrame frame;
  std::shared_ptr<const pipeline::StereoResult> result;  // null when the chain failed
  bool marker_seen = false;
  bool desk_from_stereo = false;  // no marker, the desk measured in the stereo pair
  std::string error;               // why there is no result (marker not in view, ...)
  int canny_high = 0, hough = 0;   // thresholds the chain ran with
  ControllerInfo controller;
  double process_ms = 0;           // controller + chain on this pair
  unsigned long long dropped_frames = 0;  // camera frames replaced unread so far
  unsigned long long processed_frames = 0;
};

// A quality surface to compute on the left image's ROI.
struct SurfaceRequest {
  cv::Mat image;  // delivered, with its ROI in delivered pixels
  ImageRoi roi;
  int working_width_px = 0;  // the chain's working resolution (pipeline/working_scale.h)
  segmentation::BoundaryOptions boundary;
  control::SurfaceGrid grid;
  unsigned long long sequence = 0;
};

struct SurfaceResult {
  control::QualitySurface surface;
  double compute_ms = 0;
  unsigned long long sequence = 0;
  std::string error;
};

// The operator's confirmed choice: the book the arm should fetch, in the robot base frame.
struct FetchRequest {
  int id = -1;
  cv::Vec3d position_m;     // object frame origin
  cv::Matx33d world_from_book;
  double phi_deg = 0, theta_deg = 0, psi_deg = 0;
  Corners3 corners_world;
  double width_m = 0, height_m = 0;
  double confidence = 0;
  double timestamp_s = 0;   // of the frame the pose was measured in
};

void registerMetaTypes();  // once, before any queued connection carries these

}  // namespace rovis::ui

Q_DECLARE_METATYPE(rovis::ui::ProcessedFrame)
Q_DECLARE_METATYPE(rovis::ui::SurfaceRequest)
Q_DECLARE_METATYPE(rovis::ui::SurfaceResult)
Q_DECLARE_METATYPE(rovis::ui::FetchRequest)
Q_DECLARE_METATYPE(rovis::drivers::PanTiltState)
Q_DECLARE_METATYPE(rovis::drivers::StereoFrame)
