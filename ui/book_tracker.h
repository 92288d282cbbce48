#pragma once
// Stable book ids across frames. The chain numbers its books 0..n-1 per stereo pair; the
// operator selects a book and expects it to keep its id while the camera keeps looking (and
// while a frame misses it). Books are matched to the previous ones by 3D position, nearest
// first; a book missed in more than max_missed frames in a row is dropped. Plain C++ (no Qt).
#include <vector>

#include "pipeline/recognition_chain.h"

namespace rovis::ui {

struct TrackerOptions {
  double match_m = 0.03;  // a detection this close to a known book is that book
  int max_missed = 4;     // frames without a detection before a book disappears
};

struct TrackedBook {
  int id = 0;                // stable, 1, 2, ... (also written into book.id)
  pipeline::Book3D book;     // the latest detection
  int hits = 0;              // frames it was detected in
  int missed = 0;            // frames in a row it was not
};

class BookTracker {
 public:
  explicit BookTracker(const TrackerOptions& options = {}) : o_(options) {}
  void update(const std::vector<pipeline::Book3D>& books);  // one processed frame
  const std::vector<TrackedBook>& books() const { return tracks_; }  // sorted by id
  void reset();

 private:
  TrackerOptions o_;
  std::vector<TrackedBook> tracks_;
  int next_id_ = 1;
};

}  // namespace rovis::ui
