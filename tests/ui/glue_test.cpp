// The Qt-free glue: the newest-frame-wins mailbox and the stable book ids.
#include <gtest/gtest.h>

#include <thread>

#include "ui/book_tracker.h"
#include "ui/frame_mailbox.h"

namespace rovis::ui {
namespace {

TEST(Mailbox, NewestWinsAndDropsAreCounted) {
  Mailbox<int> box;
  EXPECT_FALSE(box.take());
  EXPECT_TRUE(box.put(1));   // empty: wake the consumer
  EXPECT_FALSE(box.put(2));  // full: replaced, no second wake-up
  EXPECT_FALSE(box.put(3));
  EXPECT_EQ(box.dropped(), 2u);
  EXPECT_EQ(*box.take(), 3);
  EXPECT_FALSE(box.take());
  EXPECT_TRUE(box.put(4));
}

TEST(Mailbox, ProducerAndConsumerThreads) {
  Mailbox<int> box;
  std::thread producer([&] {
    for (int i = 1; i <= 10000; ++i) box.put(i);
  });
  int last = 0, got = 0;
  while (last < 10000) {
    if (auto v = box.take()) {
      EXPECT_GT(*v, last);  // never an older item after a newer one
      last = *v;
      ++got;
    }
  }
  producer.join();
  EXPECT_EQ(got + box.dropped(), 10000u);
}

pipeline::Book3D book(double x, double y) {
  pipeline::Book3D b;
  b.frame.origin = {x, y, 0.03};
  return b;
}

TEST(BookTracker, IdsStayWithTheBooks) {
  TrackerOptions o;
  o.max_missed = 2;
  BookTracker t(o);
  t.update({book(0.6, 0.1), book(0.7, -0.2)});
  ASSERT_EQ(t.books().size(), 2u);
  EXPECT_EQ(t.books()[0].id, 1);
  EXPECT_EQ(t.books()[1].id, 2);
  // Next frame: the chain lists them the other way round, with a little noise.
  t.update({book(0.701, -0.2), book(0.6, 0.101)});
  ASSERT_EQ(t.books().size(), 2u);
  EXPECT_NEAR(t.books()[0].book.frame.origin[0], 0.6, 1e-9);
  EXPECT_EQ(t.books()[0].book.id, 1);
  // Book 2 missed twice: kept; a third time: gone. A new book gets a new id.
  t.update({book(0.6, 0.1)});
  t.update({book(0.6, 0.1)});
  EXPECT_EQ(t.books().size(), 2u);
  t.update({book(0.6, 0.1), book(0.9, 0.3)});
  ASSERT_EQ(t.books().size(), 2u);
  EXPECT_EQ(t.books()[1].id, 3);
  t.reset();
  EXPECT_TRUE(t.books().empty());
}

}  // namespace
}  // namespace rovis::ui
