#include <gtest/gtest.h>

#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"

// The 2D recognition of one image (rovis-cli detect --left): with the desk marker in view and
// without it, on simulated desks seen obliquely from above.
namespace rovis::pipeline {
namespace {

struct Count {
  int required = 0, found = 0, detections = 0;
};

Count recognise(int first, int n, bool marker, ChainOptions o = {}) {
  o.whole_image_without_marker = true;
  Count c;
  for (int seed = first; seed < first + n; ++seed) {
    const auto r = test::renderDesk(seed, marker);
    const ViewResult v = recognizeView(r.left, std::nullopt, o);
    EXPECT_EQ(v.marker.has_value(), marker) << seed;
    EXPECT_EQ(v.roi.image_from_desk.has_value(), marker) << seed;
    c.detections += static_cast<int>(v.books.size());
    for (const auto& b : v.books) {
      if (!v.marker) continue;
      // Nothing lies on a marker in view: no outline round it (the desk's border) is a book.
      const auto& m = v.marker->corners;
      EXPECT_FALSE(quadInside(Quad{m[0], m[1], m[2], m[3]}, b.corners)) << seed;
    }
    for (const auto& t : r.truth.books) {
      if (std::max(t.occluded_left, t.occluded_right) >= 0.3 || t.in_image_left < 0.95) continue;
      ++c.required;
      for (const auto& b : v.books)
        if (maxCornerDistance(b.corners, t.corners_left) < 8) {
          ++c.found;
          break;
        }
    }
  }
  return c;
}

TEST(ViewRecognition, FindsBooksWithTheMarkersHomography) {
  // Before the marker rule the desk's own border was the only "book" (it holds every other
  // outline): 0 of 112 books found on scenes 1-40.
  const Count c = recognise(1, 10, true);
  EXPECT_GE(c.found, 0.6 * c.required) << c.found << " of " << c.required;
}

TEST(ViewRecognition, FindsBooksInTheImageWithoutTheMarker) {
  // Angles in the image, with the image tolerances (20 / 25 degrees): with the paper's 12 the
  // perspective loses most books (24 of 112 on scenes 1-40 against 78).
  const Count c = recognise(1, 10, false);
  EXPECT_GE(c.found, 0.5 * c.required) << c.found << " of " << c.required;
  ChainOptions strict;
  strict.features.image_parallel_tol_deg = strict.features.parallel_tol_deg;
  strict.features.image_perpendicular_tol_deg = strict.features.perpendicular_tol_deg;
  EXPECT_LT(recognise(1, 10, false, strict).found, c.found);
}

}  // namespace
}  // namespace rovis::pipeline
