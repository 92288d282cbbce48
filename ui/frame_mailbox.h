#pragma once
// A one-slot mailbox between a producer thread and a consumer thread: the newest item wins. A
// put() into a full slot replaces the unread item and counts it as dropped. The producer wakes
// the consumer (a queued signal) only when put() returns true, i.e. when the slot was empty, so
// the consumer's event queue never fills up with stale wake-ups.
#include <atomic>
#include <mutex>
#include <optional>

namespace rovis::ui {

template <class T>
class Mailbox {
 public:
  bool put(T item) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool was_empty = !slot_.has_value();
    if (!was_empty) ++dropped_;
    slot_ = std::move(item);
    ++put_;
    return was_empty;
  }
  std::optional<T> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<T> out = std::move(slot_);
    slot_.reset();
    return out;
  }
  unsigned long long dropped() const { return dropped_.load(); }
  unsigned long long delivered() const { return put_.load(); }

 private:
  std::mutex mutex_;
  std::optional<T> slot_;
  std::atomic<unsigned long long> dropped_{0}, put_{0};
};

}  // namespace rovis::ui
