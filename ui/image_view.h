#pragma once
// One camera image with the chain's results as toggleable overlay layers, one item group per
// layer (ROI and marker, Canny edges, Hough lines, book candidates, books). Clicking a book
// selects it. The view draws; it computes nothing but where a line leaves the ROI rectangle.
#include <vector>

#include <QGraphicsView>

#include "roi/desk_geometry.h"
#include "ui/book_tracker.h"
#include "ui/frame_types.h"

class QGraphicsItemGroup;
class QGraphicsPixmapItem;

namespace rovis::ui {

struct OverlayToggles {
  bool roi = true, edges = false, lines = true, candidates = false, books = true;
};

class ImageView : public QGraphicsView {
  Q_OBJECT
 public:
  enum class Side { kLeft, kRight };
  explicit ImageView(Side side, QWidget* parent = nullptr);

  void setDeskGeometry(const roi::DeskGeometry& g) { desk_ = g; }
  // The newest camera image (live, at the camera's rate).
  void setImage(const drivers::StereoFrame& frame);
  // The chain's result for a pair: the overlays; the image too unless a newer one is shown.
  void setFrame(const ProcessedFrame& frame);
  void setBooks(const std::vector<TrackedBook>& books);
  void setSelected(int id);
  void setLayers(const OverlayToggles& layers);
  const OverlayToggles& layers() const { return layers_; }
  void setHighContrast(bool on);
  unsigned long long framesShown() const { return frames_shown_; }      // images shown
  unsigned long long resultsShown() const { return results_shown_; }    // overlays drawn
  static constexpr int kMaxCandidatesDrawn = 400;

 signals:
  void bookClicked(int id);

 protected:
  void resizeEvent(QResizeEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;

 private:
  void clearGroup(QGraphicsItemGroup* g);
  void drawRoi(const pipeline::ViewResult& v);
  void drawEdges(const pipeline::ViewResult& v);
  void drawLines(const pipeline::ViewResult& v);
  void drawCandidates(const pipeline::ViewResult& v);
  void drawDroppedParts(const std::vector<Quad>& parts);
  void drawBooks();
  void applyVisibility();

  Side side_;
  roi::DeskGeometry desk_;
  OverlayToggles layers_;
  QGraphicsPixmapItem* image_;
  QGraphicsItemGroup *roi_, *edges_, *lines_, *candidates_, *books_;
  std::shared_ptr<const pipeline::StereoResult> result_;
  std::vector<TrackedBook> tracked_;
  int selected_ = -1;
  bool high_contrast_ = false;
  bool edges_stale_ = true;
  unsigned long long frames_shown_ = 0, results_shown_ = 0;
  unsigned long long image_sequence_ = 0;
  cv::Size image_size_;
  QRectF fit_;  // the part of the image shown: the ROI with a margin, or all of it
};

}  // namespace rovis::ui
