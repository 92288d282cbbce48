#pragma once
// The quality surface y(T_H, T_HG) as a heat map with a colour bar, the current operating
// point and the controller's path; clicking a point asks for those thresholds.
#include <vector>

#include <QImage>
#include <QWidget>

#include "control/quality_surface.h"

namespace rovis::ui {

class SurfaceView : public QWidget {
  Q_OBJECT
 public:
  explicit SurfaceView(QWidget* parent = nullptr);

  void setSurface(const control::QualitySurface& s, double compute_ms);
  void setOperatingPoint(int canny_high, int hough);
  void setPath(const std::vector<cv::Point>& path);  // (T_H, T_HG)
  int updates() const { return updates_; }
  bool hasSurface() const { return !heat_.isNull(); }
  // Widget position of a threshold pair inside the plot (for tests and tooltips).
  QPointF toWidget(double canny_high, double hough) const;
  QSize sizeHint() const override { return {420, 300}; }
  QSize minimumSizeHint() const override { return {260, 200}; }

 signals:
  void thresholdsPicked(int canny_high, int hough);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void changeEvent(QEvent* e) override;

 private:
  QRectF plotRect() const;
  QRectF barRect() const;

  control::SurfaceGrid grid_;
  QImage heat_;
  double y_max_ = 0, compute_ms_ = 0;
  cv::Point best_{-1, -1};
  int th_ = 70, thg_ = 30;
  std::vector<cv::Point> path_;
  int updates_ = 0;
};

// Colour for t in [0, 1]: dark blue -> purple -> orange -> light yellow (perceptually ordered).
QRgb heatColour(double t);

}  // namespace rovis::ui
