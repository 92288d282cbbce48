#pragma once
// Which book the operator has highlighted, in step across the list, the images and the 3D view,
// and the confirmation that turns it into a fetch request for the arm. Made for limited hand
// control: next/previous/confirm/cancel need no pointing, and in scanning mode the highlight
// steps through the books on a timer so that a single switch (confirm) is enough.
#include <vector>

#include <QObject>
#include <QTimer>

#include "ui/book_tracker.h"
#include "ui/frame_types.h"

namespace rovis::ui {

class BookSelection : public QObject {
  Q_OBJECT
 public:
  explicit BookSelection(QObject* parent = nullptr);

  // The books of the latest frame. The highlighted book stays highlighted while it is tracked.
  void setBooks(const std::vector<TrackedBook>& books, double timestamp_s = 0);
  const std::vector<TrackedBook>& books() const { return books_; }
  int current() const { return current_; }        // book id, -1 = none
  const TrackedBook* currentBook() const;
  bool scanning() const { return timer_.isActive(); }
  int scanIntervalMs() const { return timer_.interval(); }

  static FetchRequest requestFor(const TrackedBook& b, double timestamp_s);

 public slots:
  void select(int id);  // -1 clears
  void next();          // wraps around; from none: the first book
  void previous();
  void cancel();        // clears the highlight, stops scanning
  void confirm();       // emits fetchRequested for the highlighted book (and stops scanning)
  void setScanning(bool on);
  void setScanInterval(int ms);

 signals:
  void currentChanged(int id);
  void booksChanged();
  void fetchRequested(const rovis::ui::FetchRequest& request);
  void cancelled();
  void scanningChanged(bool on);
  void nothingToConfirm();

 private:
  int indexOf(int id) const;
  std::vector<TrackedBook> books_;
  int current_ = -1;
  double timestamp_s_ = 0;
  QTimer timer_;
};

}  // namespace rovis::ui
