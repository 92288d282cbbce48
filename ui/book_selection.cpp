#include "ui/book_selection.h"

namespace rovis::ui {

BookSelection::BookSelection(QObject* parent) : QObject(parent) {
  timer_.setInterval(1500);
  connect(&timer_, &QTimer::timeout, this, &BookSelection::next);
}

int BookSelection::indexOf(int id) const {
  for (size_t i = 0; i < books_.size(); ++i)
    if (books_[i].id == id) return static_cast<int>(i);
  return -1;
}

const TrackedBook* BookSelection::currentBook() const {
  const int i = indexOf(current_);
  return i < 0 ? nullptr : &books_[i];
}

void BookSelection::setBooks(const std::vector<TrackedBook>& books, double timestamp_s) {
  books_ = books;
  timestamp_s_ = timestamp_s;
  emit booksChanged();
  if (current_ >= 0 && indexOf(current_) < 0) {
    current_ = -1;
    emit currentChanged(-1);
  }
}

void BookSelection::select(int id) {
  if (id >= 0 && indexOf(id) < 0) return;
  if (id == current_) return;
  current_ = id;
  emit currentChanged(id);
}

void BookSelection::next() {
  if (books_.empty()) return;
  const int i = indexOf(current_);
  select(books_[(i + 1) % static_cast<int>(books_.size())].id);
}

void BookSelection::previous() {
  if (books_.empty()) return;
  const int n = static_cast<int>(books_.size());
  const int i = indexOf(current_);
  select(books_[i < 0 ? n - 1 : (i + n - 1) % n].id);
}

void BookSelection::cancel() {
  setScanning(false);
  select(-1);
  emit cancelled();
}

FetchRequest BookSelection::requestFor(const TrackedBook& b, double timestamp_s) {
  FetchRequest r;
  r.id = b.id;
  r.position_m = b.book.frame.origin;
  r.world_from_book = b.book.frame.R;
  r.phi_deg = b.book.frame.phi_deg;
  r.theta_deg = b.book.frame.theta_deg;
  r.psi_deg = b.book.frame.psi_deg;
  r.corners_world = b.book.corners_world;
  r.width_m = b.book.frame.width_m;
  r.height_m = b.book.frame.height_m;
  r.confidence = b.book.confidence;
  r.timestamp_s = timestamp_s;
  return r;
}

void BookSelection::confirm() {
  const TrackedBook* b = currentBook();
  if (!b) {
    emit nothingToConfirm();
    return;
  }
  const FetchRequest r = requestFor(*b, timestamp_s_);
  setScanning(false);
  emit fetchRequested(r);
}

void BookSelection::setScanning(bool on) {
  if (on == scanning()) return;
  if (on) {
    timer_.start();
    if (current_ < 0) next();
  } else {
    timer_.stop();
  }
  emit scanningChanged(on);
}

void BookSelection::setScanInterval(int ms) { timer_.setInterval(std::max(300, ms)); }

}  // namespace rovis::ui
