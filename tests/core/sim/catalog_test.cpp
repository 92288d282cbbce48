// The book catalog: distinct books, scenes drawn from it without replacement, and scenes without
// it exactly as before catalogs existed.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

TEST(SimCatalog, BooksAreDistinctAndInTheGeneratorsRanges) {
  const std::vector<BookSpec> c = libraryCatalog();
  ASSERT_EQ(c.size(), 30u);
  std::set<std::string> titles;
  std::set<uint64_t> seeds;
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_GE(c[i].length_m, 0.17);
    EXPECT_LE(c[i].length_m, 0.32);
    EXPECT_GE(c[i].width_m, 0.11);
    EXPECT_LE(c[i].width_m, std::min(0.24, c[i].length_m));
    EXPECT_GE(c[i].height_m, 0.012);
    EXPECT_LE(c[i].height_m, 0.06);
    EXPECT_FALSE(c[i].title.empty());
    titles.insert(c[i].title);
    seeds.insert(c[i].texture_seed);
    for (size_t j = 0; j < i; ++j) {
      const double d =
          std::max(std::abs(c[i].length_m - c[j].length_m), std::abs(c[i].width_m - c[j].width_m));
      EXPECT_GE(d, 0.01) << "books " << i << " and " << j << " have the same footprint";
    }
  }
  EXPECT_EQ(titles.size(), c.size());
  EXPECT_EQ(seeds.size(), c.size());
}

TEST(SimCatalog, DeterministicPerSeed) {
  const auto a = libraryCatalog(12, 5), b = libraryCatalog(12, 5), other = libraryCatalog(12, 6);
  ASSERT_EQ(a.size(), 12u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].length_m, b[i].length_m);
    EXPECT_EQ(a[i].texture_seed, b[i].texture_seed);
    EXPECT_EQ(a[i].title, b[i].title);
  }
  EXPECT_NE(a[0].texture_seed, other[0].texture_seed);
  EXPECT_EQ(libraryCatalog(60).size(), 60u);
  EXPECT_THROW(libraryCatalog(0), Error);
  EXPECT_THROW(libraryCatalog(61), Error);
}

TEST(SimCatalog, ScenesDrawBooksWithoutReplacement) {
  SceneOptions opt;
  opt.catalog = libraryCatalog();
  std::set<int> seen;
  int stacked = 0, clutter = 0, books = 0;
  for (uint64_t seed = 0; seed < 120; ++seed) {
    const Scene s = generateScene(seed, opt);
    std::set<int> in_scene;
    for (const DeskObject& o : s.objects) {
      if (o.kind != ObjectKind::kBook) {
        EXPECT_EQ(o.catalog_index, -1);
        ++clutter;
        continue;
      }
      ++books;
      ASSERT_GE(o.catalog_index, 0);
      ASSERT_LT(o.catalog_index, 30);
      EXPECT_TRUE(in_scene.insert(o.catalog_index).second)
          << "seed " << seed << ": catalog book " << o.catalog_index << " twice";
      const BookSpec& spec = opt.catalog[o.catalog_index];
      EXPECT_EQ(o.length_m, spec.length_m);
      EXPECT_EQ(o.width_m, spec.width_m);
      EXPECT_EQ(o.height_m, spec.height_m);
      EXPECT_EQ(o.texture_seed, spec.texture_seed);
      EXPECT_EQ(o.title, spec.title);
      stacked += o.rests_on >= 0;
      seen.insert(o.catalog_index);
    }
    EXPECT_GE(static_cast<int>(in_scene.size()), opt.min_books);
    EXPECT_LE(static_cast<int>(in_scene.size()), opt.max_books);
  }
  EXPECT_EQ(seen.size(), 30u) << "every catalog book appears somewhere";
  EXPECT_GT(stacked, 5);
  EXPECT_GT(clutter, 120);
  EXPECT_GT(books, 250);
}

TEST(SimCatalog, SmallCatalogLimitsTheBooksPerScene) {
  SceneOptions opt;
  opt.catalog = libraryCatalog(2);
  for (uint64_t seed = 0; seed < 20; ++seed) {
    int n = 0;
    for (const auto& o : generateScene(seed, opt).objects) n += o.kind == ObjectKind::kBook;
    EXPECT_LE(n, 2);
    EXPECT_GE(n, 1);
  }
  opt.min_books = 3;
  EXPECT_THROW(opt.check(), Error);
  opt = {};
  opt.catalog = libraryCatalog(3);
  opt.catalog[1].width_m = opt.catalog[1].length_m + 0.01;
  EXPECT_THROW(opt.check(), Error);
  opt.catalog[1].width_m = 0.1;
  opt.catalog[1].height_m = std::nan("");
  EXPECT_THROW(opt.check(), Error);
}

// Scenes drawn before catalogs existed (values recorded from that generator): the random draws
// of a scene without a catalog must not change, or every figure measured so far would move.
TEST(SimCatalog, ScenesWithoutCatalogAreUnchanged) {
  const Scene s0 = generateScene(0);
  ASSERT_EQ(s0.objects.size(), 8u);
  const DeskObject& b = s0.objects[0];
  EXPECT_EQ(b.catalog_index, -1);
  EXPECT_DOUBLE_EQ(b.centre.x, 0.74691216504251901);
  EXPECT_DOUBLE_EQ(b.centre.y, 0.088753868776814848);
  EXPECT_DOUBLE_EQ(b.yaw_deg, 129.27615120564977);
  EXPECT_DOUBLE_EQ(b.length_m, 0.19809496381231348);
  EXPECT_EQ(b.texture_seed, 15699211234592802992ull);
  EXPECT_EQ(b.title, "Modern");
  EXPECT_EQ(s0.objects[4].title, "Dreams Glass");
  EXPECT_EQ(s0.objects[7].texture_seed, 15691586288041827380ull);
  const Scene s3 = generateScene(3);
  ASSERT_EQ(s3.objects.size(), 6u);
  EXPECT_EQ(s3.objects[1].title, "Language");
  EXPECT_EQ(s3.objects[5].texture_seed, 7316333378020742061ull);
}

}  // namespace
}  // namespace rovis::sim
