#include "ui/book_tracker.h"

#include <algorithm>
#include <tuple>

namespace rovis::ui {

void BookTracker::reset() {
  tracks_.clear();
  next_id_ = 1;
}

void BookTracker::update(const std::vector<pipeline::Book3D>& books) {
  std::vector<std::tuple<double, size_t, size_t>> pairs;  // distance, track, detection
  for (size_t t = 0; t < tracks_.size(); ++t)
    for (size_t d = 0; d < books.size(); ++d) {
      const double dist = cv::norm(tracks_[t].book.frame.origin - books[d].frame.origin);
      if (dist < o_.match_m) pairs.emplace_back(dist, t, d);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), det_used(books.size(), false);
  for (const auto& [dist, t, d] : pairs) {
    if (track_used[t] || det_used[d]) continue;
    track_used[t] = det_used[d] = true;
    tracks_[t].book = books[d];
    tracks_[t].book.id = tracks_[t].id;
    ++tracks_[t].hits;
    tracks_[t].missed = 0;
  }
  for (size_t t = 0; t < tracks_.size(); ++t)
    if (!track_used[t]) ++tracks_[t].missed;
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const TrackedBook& b) { return b.missed > o_.max_missed; }),
                tracks_.end());
  for (size_t d = 0; d < books.size(); ++d) {
    if (det_used[d]) continue;
    TrackedBook b;
    b.id = next_id_++;
    b.book = books[d];
    b.book.id = b.id;
    b.hits = 1;
    tracks_.push_back(b);
  }
  // ids grow with creation, so appending keeps the list sorted by id
}

}  // namespace rovis::ui
