#pragma once
// Stereo chessboard views rendered through a known rig (no lens distortion): an exact oracle
// for the calibration. A 10 x 7 squares board (9 x 6 inner corners) of 30 mm squares with a
// white margin, seen by a pinhole camera K [R | t] (board frame: x, y on the board, metres,
// origin at the first inner corner), 640x480 grey.
#include <string>
#include <utility>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace rovis::test {

constexpr double kBoardSquare = 0.03;
constexpr int kBoardPxPerSquare = 60;

inline cv::Mat boardImage() {
  const int margin = kBoardPxPerSquare;
  cv::Mat b(7 * kBoardPxPerSquare + 2 * margin, 10 * kBoardPxPerSquare + 2 * margin, CV_8U, cv::Scalar(255));
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 10; ++x)
      if ((x + y) % 2 == 0)
        b(cv::Rect(margin + x * kBoardPxPerSquare, margin + y * kBoardPxPerSquare, kBoardPxPerSquare,
                   kBoardPxPerSquare))
            .setTo(0);
  return b;
}

inline cv::Mat boardView(const cv::Mat& board, const cv::Matx33d& K, const cv::Matx33d& R, const cv::Vec3d& t) {
  // Board image pixel (centre convention) -> board metres: the first inner corner is at pixel
  // edge margin + kBoardPxPerSquare, i.e. coordinate 2 * kBoardPxPerSquare - 0.5.
  const double m = kBoardSquare / kBoardPxPerSquare, o = -(2 * kBoardPxPerSquare - 0.5) * m;
  const cv::Matx33d S(m, 0, o, 0, m, o, 0, 0, 1);
  const cv::Matx33d H = K * cv::Matx33d(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]) * S;
  cv::Mat out(480, 640, CV_8U, cv::Scalar(128));
  cv::warpPerspective(board, out, cv::Mat(H), out.size(), cv::INTER_AREA, cv::BORDER_TRANSPARENT);
  cv::GaussianBlur(out, out, {0, 0}, 0.7);
  return out;
}

inline cv::Matx33d rotation(double ax, double ay, double az) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(ax, ay, az), R);
  return R;
}

struct SyntheticStereoBoards {
  cv::Matx33d K{600, 0, 319.5, 0, 600, 239.5, 0, 0, 1};
  cv::Matx33d R_rl = rotation(0.0, -0.03, 0.01);  // right camera from left camera
  cv::Vec3d t_rl{-0.1, 0.002, 0.001};
  std::vector<std::pair<cv::Mat, cv::Mat>> views;  // left, right
  SyntheticStereoBoards() {
    const cv::Mat b = boardImage();
    const double tilt[][3] = {{0, 0, 0}, {0.35, 0, 0}, {-0.35, 0.1, 0}, {0, 0.4, 0.1}, {0.1, -0.4, -0.1},
                              {0.3, 0.3, 0.2}, {-0.25, -0.3, 0.3}, {0.2, -0.2, -0.3}};
    for (int i = 0; i < 8; ++i) {
      const cv::Matx33d R = rotation(tilt[i][0], tilt[i][1], tilt[i][2]);
      const cv::Vec3d t(-0.12 + 0.01 * i, -0.07, 0.55 + 0.03 * (i % 3));  // board centre near the axis
      views.emplace_back(boardView(b, K, R, t), boardView(b, K, R_rl * R, R_rl * t + t_rl));
    }
  }
};

}  // namespace rovis::test
