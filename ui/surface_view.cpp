#include "ui/surface_view.h"

#include <algorithm>
#include <cmath>

#include <QEvent>
#include <QMouseEvent>
#include <QPainter>

namespace rovis::ui {

QRgb heatColour(double t) {
  static const double stops[][3] = {{0, 0, 4},      {40, 11, 84},   {120, 28, 109},
                                    {188, 55, 84},  {237, 105, 37}, {251, 180, 26},
                                    {252, 255, 164}};
  constexpr int n = 6;
  t = std::clamp(t, 0.0, 1.0) * n;
  const int i = std::min(static_cast<int>(t), n - 1);
  const double f = t - i;
  auto mix = [&](int k) { return static_cast<int>(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])); };
  return qRgb(mix(0), mix(1), mix(2));
}

SurfaceView::SurfaceView(QWidget* parent) : QWidget(parent) {
  setCursor(Qt::CrossCursor);
  setToolTip(tr("Click to set the thresholds there"));
}

void SurfaceView::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) {
    setToolTip(tr("Click to set the thresholds there"));
    update();
  }
  QWidget::changeEvent(e);
}

void SurfaceView::setSurface(const control::QualitySurface& s, double compute_ms) {
  grid_ = s.grid;
  compute_ms_ = compute_ms;
  cv::Point at;
  y_max_ = s.y.empty() ? 0 : s.maximum(&at);
  best_ = {grid_.th(at.x), grid_.thg(at.y)};
  // Row 0 of the image is the largest T_HG (the axis grows upwards).
  QImage img(s.y.cols, s.y.rows, QImage::Format_RGB32);
  for (int r = 0; r < s.y.rows; ++r) {
    QRgb* line = reinterpret_cast<QRgb*>(img.scanLine(s.y.rows - 1 - r));
    for (int c = 0; c < s.y.cols; ++c)
      line[c] = heatColour(y_max_ > 0 ? s.y.at<double>(r, c) / y_max_ : 0);
  }
  heat_ = img;
  ++updates_;
  update();
}

void SurfaceView::setOperatingPoint(int canny_high, int hough) {
  th_ = canny_high;
  thg_ = hough;
  update();
}

void SurfaceView::setPath(const std::vector<cv::Point>& path) {
  path_ = path;
  update();
}

QRectF SurfaceView::plotRect() const {
  const QFontMetrics fm(font());
  const double left = fm.horizontalAdvance("100") + fm.height() + 10;
  const double bottom = 2 * fm.height() + 8;
  const double right = fm.horizontalAdvance("0.000") + 40;
  return QRectF(left, fm.height() + 6, std::max(10.0, width() - left - right),
                std::max(10.0, height() - bottom - fm.height() - 6));
}

QRectF SurfaceView::barRect() const {
  const QRectF p = plotRect();
  return QRectF(p.right() + 10, p.top(), 14, p.height());
}

QPointF SurfaceView::toWidget(double canny_high, double hough) const {
  const QRectF p = plotRect();
  const double x0 = grid_.th_min, x1 = grid_.th_max, y0 = grid_.thg_min, y1 = grid_.thg_max;
  return {p.left() + (canny_high - x0 + 0.5 * grid_.th_step) / (x1 - x0 + grid_.th_step) * p.width(),
          p.bottom() - (hough - y0 + 0.5 * grid_.thg_step) / (y1 - y0 + grid_.thg_step) * p.height()};
}

void SurfaceView::paintEvent(QPaintEvent*) {
  QPainter g(this);
  g.fillRect(rect(), palette().window());
  g.setRenderHint(QPainter::Antialiasing);
  const QRectF p = plotRect();
  const QColor fg = palette().windowText().color();
  g.setPen(fg);
  const QFontMetrics fm(font());
  g.drawText(QRectF(0, 0, width(), fm.height() + 4), Qt::AlignCenter,
             heat_.isNull() ? tr("Quality surface y(T_H, T_HG): computing...")
                            : tr("y(T_H, T_HG), max %1 at (%2, %3), %4 ms")
                                  .arg(y_max_, 0, 'f', 4).arg(best_.x).arg(best_.y)
                                  .arg(compute_ms_, 0, 'f', 0));
  if (heat_.isNull()) {
    g.drawRect(p);
    return;
  }
  g.drawImage(p, heat_);
  g.drawRect(p);
  // Axes.
  for (int t = grid_.th_min; t <= grid_.th_max; t += 50) {
    const QPointF a = toWidget(t, grid_.thg_min);
    g.drawLine(QPointF(a.x(), p.bottom()), QPointF(a.x(), p.bottom() + 4));
    g.drawText(QRectF(a.x() - 20, p.bottom() + 4, 40, fm.height()), Qt::AlignCenter, QString::number(t));
  }
  for (int t = grid_.thg_min; t <= grid_.thg_max; t += 20) {
    const QPointF a = toWidget(grid_.th_min, t);
    g.drawLine(QPointF(p.left() - 4, a.y()), QPointF(p.left(), a.y()));
    g.drawText(QRectF(0, a.y() - fm.height() / 2.0, p.left() - 6, fm.height()),
               Qt::AlignRight | Qt::AlignVCenter, QString::number(t));
  }
  g.drawText(QRectF(p.left(), p.bottom() + fm.height() + 4, p.width(), fm.height()),
             Qt::AlignCenter, tr("Canny threshold T_H"));
  g.save();
  g.translate(fm.height() / 2.0 + 1, p.center().y());
  g.rotate(-90);
  g.drawText(QRectF(-p.height() / 2, -fm.height() / 2.0, p.height(), fm.height()), Qt::AlignCenter,
             tr("Hough threshold T_HG"));
  g.restore();
  // Colour bar.
  const QRectF b = barRect();
  for (int i = 0; i < static_cast<int>(b.height()); ++i)
    g.fillRect(QRectF(b.left(), b.bottom() - i - 1, b.width(), 1),
               QColor(heatColour(i / std::max(1.0, b.height() - 1))));
  g.drawRect(b);
  g.drawText(QPointF(b.right() + 3, b.top() + fm.ascent()), QString::number(y_max_, 'f', 3));
  g.drawText(QPointF(b.right() + 3, b.bottom()), "0");
  // Controller path and operating point.
  if (path_.size() > 1) {
    QPolygonF poly;
    for (const auto& q : path_) poly << toWidget(q.x, q.y);
    g.setPen(QPen(QColor(0, 255, 255), 2));
    g.drawPolyline(poly);
    for (const QPointF& q : poly) g.drawEllipse(q, 2.5, 2.5);
  }
  const QPointF op = toWidget(th_, thg_);
  g.setPen(QPen(Qt::white, 3));
  g.drawEllipse(op, 7, 7);
  g.setPen(QPen(Qt::black, 1.5));
  g.drawEllipse(op, 7, 7);
  g.drawLine(op - QPointF(11, 0), op + QPointF(11, 0));
  g.drawLine(op - QPointF(0, 11), op + QPointF(0, 11));
}

void SurfaceView::mousePressEvent(QMouseEvent* e) {
  const QRectF p = plotRect();
  const QPointF at = e->position();
  if (!p.contains(at)) return;
  const double fx = (at.x() - p.left()) / p.width(), fy = (p.bottom() - at.y()) / p.height();
  const int th = std::clamp(static_cast<int>(std::lround(grid_.th_min + fx * (grid_.th_max - grid_.th_min))),
                            0, 255);
  const int thg = std::clamp(
      static_cast<int>(std::lround(grid_.thg_min + fy * (grid_.thg_max - grid_.thg_min))), 0, 100);
  emit thresholdsPicked(th, thg);
}

}  // namespace rovis::ui
