#include "ui/image_view.h"

#include <cmath>
#include <optional>

#include <QGraphicsItemGroup>
#include <QGraphicsPathItem>
#include <QGraphicsPixmapItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsSimpleTextItem>
#include <QMouseEvent>

namespace rovis::ui {
namespace {

constexpr int kBookIdRole = 0;

QPolygonF polygon(const Quad& q) {
  QPolygonF p;
  for (const auto& c : q) p << QPointF(c.x, c.y);
  return p;
}

QPen cosmetic(const QColor& c, double width, Qt::PenStyle style = Qt::SolidLine) {
  QPen p(c, width, style);
  p.setCosmetic(true);
  return p;
}

// The part of the line x cos(t) + y sin(t) = rho inside the rectangle, if any.
std::optional<QLineF> clip(const segmentation::Line& l, const QRectF& r) {
  const cv::Point2d f = l.foot(), d = l.direction();
  double t0 = -1e9, t1 = 1e9;
  const double lo[2] = {r.left(), r.top()}, hi[2] = {r.right(), r.bottom()};
  const double p[2] = {f.x, f.y}, v[2] = {d.x, d.y};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(v[k]) < 1e-12) {
      if (p[k] < lo[k] || p[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - p[k]) / v[k], b = (hi[k] - p[k]) / v[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 >= t1) return std::nullopt;
  return QLineF(f.x + t0 * d.x, f.y + t0 * d.y, f.x + t1 * d.x, f.y + t1 * d.y);
}

QGraphicsSimpleTextItem* label(const QString& text, const QPointF& at, const QColor& colour,
                               int point_size, QGraphicsItem* parent) {
  auto* t = new QGraphicsSimpleTextItem(text, parent);
  QFont f = t->font();
  f.setPointSize(point_size);
  f.setBold(true);
  t->setFont(f);
  t->setBrush(colour);
  t->setPen(cosmetic(Qt::black, 0.6));
  t->setPos(at);
  t->setFlag(QGraphicsItem::ItemIgnoresTransformations);  // readable at any zoom
  return t;
}

}  // namespace

ImageView::ImageView(Side side, QWidget* parent) : QGraphicsView(parent), side_(side) {
  setScene(new QGraphicsScene(this));
  setBackgroundBrush(Qt::black);
  setRenderHint(QPainter::Antialiasing);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setFocusPolicy(Qt::NoFocus);  // the keyboard drives the selection, not the view
  image_ = scene()->addPixmap(QPixmap());
  for (auto** g : {&edges_, &lines_, &candidates_, &roi_, &books_}) *g = scene()->createItemGroup({});
  applyVisibility();
  setMinimumSize(320, 240);
}

void ImageView::clearGroup(QGraphicsItemGroup* g) {
  for (QGraphicsItem* child : g->childItems()) delete child;
}

void ImageView::setLayers(const OverlayToggles& layers) {
  const bool need_edges = layers.edges && !layers_.edges && edges_stale_;
  layers_ = layers;
  if (need_edges && result_) drawEdges(side_ == Side::kLeft ? result_->left : result_->right);
  applyVisibility();
}

void ImageView::applyVisibility() {
  roi_->setVisible(layers_.roi);
  edges_->setVisible(layers_.edges);
  lines_->setVisible(layers_.lines);
  candidates_->setVisible(layers_.candidates);
  books_->setVisible(layers_.books);
}

void ImageView::setHighContrast(bool on) {
  high_contrast_ = on;
  drawBooks();
}

void ImageView::setImage(const drivers::StereoFrame& frame) {
  const cv::Mat& img = side_ == Side::kLeft ? frame.left : frame.right;
  if (img.empty() || frame.sequence < image_sequence_) return;
  image_sequence_ = frame.sequence;
  {
    const QImage q(img.data, img.cols, img.rows, static_cast<int>(img.step), QImage::Format_BGR888);
    image_->setPixmap(QPixmap::fromImage(q));  // copies
    const QRectF bounds(0, 0, img.cols, img.rows);
    if (image_size_ != img.size()) {
      image_size_ = img.size();
      scene()->setSceneRect(bounds);
      fit_ = bounds;
      fitInView(fit_, Qt::KeepAspectRatio);
    }
  }
  ++frames_shown_;
}

void ImageView::setFrame(const ProcessedFrame& frame) {
  if (frame.frame.sequence > image_sequence_) setImage(frame.frame);
  result_ = frame.result;
  for (auto* g : {roi_, edges_, lines_, candidates_}) clearGroup(g);
  edges_stale_ = true;
  if (result_) {
    const pipeline::ViewResult& v = side_ == Side::kLeft ? result_->left : result_->right;
    // Show the desk region large (where all the overlays are), not the whole image.
    const cv::Rect& r = v.roi.rect;
    const QRectF roi = QRectF(r.x, r.y, r.width, r.height)
                           .adjusted(-24, -24, 24, 24)
                           .intersected(scene()->sceneRect());
    if (std::abs(roi.left() - fit_.left()) + std::abs(roi.top() - fit_.top()) +
            std::abs(roi.width() - fit_.width()) + std::abs(roi.height() - fit_.height()) > 40) {
      fit_ = roi;
      fitInView(fit_, Qt::KeepAspectRatio);
    }
    drawRoi(v);
    if (layers_.edges) drawEdges(v);  // the costly layer is built only when shown
    drawLines(v);
    drawCandidates(v);
    if (side_ == Side::kLeft) drawDroppedParts(result_->dropped_parts_left);
  }
  ++results_shown_;
}

void ImageView::drawRoi(const pipeline::ViewResult& v) {
  const cv::Rect& r = v.roi.rect;
  auto* rect = new QGraphicsRectItem(r.x, r.y, r.width, r.height, roi_);
  rect->setPen(cosmetic(QColor(255, 220, 0), 2, Qt::DashLine));
  if (v.marker) {
    Quad q;
    for (int i = 0; i < 4; ++i) q[i] = v.marker->corners[i];
    auto* m = new QGraphicsPolygonItem(polygon(q), roi_);
    m->setPen(cosmetic(QColor(255, 0, 255), 3));
    label(tr("marker %1").arg(v.marker->id), QPointF(q[0].x, q[0].y - 4), QColor(255, 0, 255), 10,
          roi_);
    const auto desk = roi::deskPolygon(*v.marker, desk_);
    QPolygonF d;
    for (const auto& c : desk) d << QPointF(c.x, c.y);
    auto* dp = new QGraphicsPolygonItem(d, roi_);
    dp->setPen(cosmetic(QColor(0, 255, 120), 2));
  }
}

void ImageView::drawEdges(const pipeline::ViewResult& v) {
  clearGroup(edges_);
  edges_stale_ = false;
  const cv::Mat& e = v.segmentation.edges;
  if (e.empty()) return;
  QImage q(e.data, e.cols, e.rows, static_cast<int>(e.step), QImage::Format_Indexed8);
  QList<QRgb> table(256, qRgba(0, 0, 0, 0));
  for (int i = 1; i < 256; ++i) table[i] = qRgba(0, 255, 255, 255);
  q.setColorTable(table);
  auto* item = new QGraphicsPixmapItem(QPixmap::fromImage(q), edges_);
  item->setPos(v.roi.rect.x, v.roi.rect.y);
}

void ImageView::drawLines(const pipeline::ViewResult& v) {
  const cv::Rect& r = v.roi.rect;
  const QRectF rect(r.x, r.y, r.width, r.height);
  QPainterPath path;
  for (const auto& l : v.segmentation.lines)
    if (auto s = clip(l, rect)) {
      path.moveTo(s->p1());
      path.lineTo(s->p2());
    }
  auto* item = new QGraphicsPathItem(path, lines_);
  item->setPen(cosmetic(QColor(255, 60, 60), 1.5));
}

void ImageView::drawCandidates(const pipeline::ViewResult& v) {
  QPainterPath path;
  const int n = std::min<int>(static_cast<int>(v.candidates.size()), kMaxCandidatesDrawn);
  for (int i = 0; i < n; ++i) path.addPolygon(polygon(v.candidates[i].corners)), path.closeSubpath();
  auto* item = new QGraphicsPathItem(path, candidates_);
  item->setPen(cosmetic(QColor(80, 160, 255, 160), 1));
}

void ImageView::drawDroppedParts(const std::vector<Quad>& parts) {
  // Outlines chosen as books but not reported: the surface runs on beyond one of their sides
  // (ChainOptions::max_surface_beyond). Shown with the candidates, for whoever tunes the chain.
  for (const Quad& q : parts) {
    auto* p = new QGraphicsPolygonItem(polygon(q), candidates_);
    p->setPen(cosmetic(QColor(255, 150, 0), 2, Qt::DashLine));
    // Beside its first corner: a book tracked from earlier frames may still be labelled inside.
    label(tr("cover part"), QPointF(q[0].x, q[0].y - 14), QColor(255, 150, 0), 10, candidates_);
  }
}

void ImageView::setBooks(const std::vector<TrackedBook>& books) {
  tracked_ = books;
  drawBooks();
}

void ImageView::setSelected(int id) {
  if (id == selected_) return;
  selected_ = id;
  drawBooks();
}

void ImageView::drawBooks() {
  clearGroup(books_);
  const int text = high_contrast_ ? 16 : 12;
  for (const auto& t : tracked_) {
    const Quad& q = side_ == Side::kLeft ? t.book.corners_left : t.book.corners_right;
    const bool sel = t.id == selected_;
    const QColor colour = sel ? QColor(255, 255, 0) : QColor(0, 255, 0);
    auto* p = new QGraphicsPolygonItem(polygon(q), books_);
    p->setPen(cosmetic(colour, sel ? 5 : (high_contrast_ ? 3.5 : 2.5)));
    p->setBrush(sel ? QColor(255, 255, 0, 70) : QColor(0, 255, 0, 25));
    p->setData(kBookIdRole, t.id);
    if (t.missed > 0) p->setOpacity(0.5);  // not seen in the latest frame
    for (int i = 0; i < 4; ++i)
      label(QString::number(i + 1), QPointF(q[i].x, q[i].y), colour, text - 2, p);
    const cv::Point2d c = diagonalIntersection(q);
    label(tr("Book %1").arg(t.id), QPointF(c.x, c.y), colour, text + 2, p);
  }
}

void ImageView::resizeEvent(QResizeEvent* e) {
  QGraphicsView::resizeEvent(e);
  if (!fit_.isEmpty()) fitInView(fit_, Qt::KeepAspectRatio);
}

void ImageView::mousePressEvent(QMouseEvent* e) {
  const QPointF at = mapToScene(e->position().toPoint());
  for (QGraphicsItem* item : scene()->items(at)) {
    for (QGraphicsItem* i = item; i; i = i->parentItem())
      if (i->data(kBookIdRole).isValid() && books_->isVisible()) {
        emit bookClicked(i->data(kBookIdRole).toInt());
        return;
      }
  }
  QGraphicsView::mousePressEvent(e);
}

}  // namespace rovis::ui
