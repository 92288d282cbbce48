// libraryCatalog: a fixed collection of distinct books (the paper's 30 book objects), drawn once
// from the same ranges the scene generator uses for a random book.
//
// Distinct means: no two titles alike, no two texture seeds alike (so no two covers alike), and
// footprints that differ by at least kMinSizeStep in length or in width, so that every book can be
// told from every other by its size alone, as a librarian would.
#include <algorithm>
#include <cmath>
#include <set>

#include "sim/internal.h"

namespace rovis::sim {
namespace {

constexpr double kMinSizeStep = 0.01;  // metres
constexpr int kAttemptsPerBook = 2000;

bool sizeTaken(const std::vector<BookSpec>& books, const BookSpec& b) {
  for (const auto& o : books)
    if (std::abs(o.length_m - b.length_m) < kMinSizeStep &&
        std::abs(o.width_m - b.width_m) < kMinSizeStep)
      return true;
  return false;
}

}  // namespace

std::vector<BookSpec> libraryCatalog(int n, uint64_t seed) {
  // The (length, width) ranges cover about 170 cm^2; books 1 cm apart fill them randomly to
  // roughly 90 before no room is left, so 60 is always reachable.
  detail::require(n >= 1 && n <= 60,
                  "libraryCatalog: n must be in [1, 60], got " + std::to_string(n));
  detail::Rng rng(detail::mixSeed(seed, 0xCA7A));
  std::vector<BookSpec> books;
  std::set<std::string> titles;
  std::set<uint64_t> seeds;
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerBook && !placed; ++attempt) {
      BookSpec b;
      b.length_m = rng.uniform(0.17, 0.32);
      b.width_m = rng.uniform(0.11, std::min(0.24, b.length_m));
      b.height_m = rng.uniform(0.012, 0.06);
      b.texture_seed = rng.bits();
      b.title = detail::randomBookTitle(rng);
      if (sizeTaken(books, b) || titles.count(b.title) || seeds.count(b.texture_seed)) continue;
      titles.insert(b.title);
      seeds.insert(b.texture_seed);
      books.push_back(b);
      placed = true;
    }
    // Cannot happen for n <= 60 (see above); an invariant, not a user error.
    detail::require(placed,
                    "libraryCatalog: could not draw " + std::to_string(n) + " distinct books");
  }
  return books;
}

}  // namespace rovis::sim
