#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "classify/min_distance_classifier.h"
#include "common/error.h"
#include "../../support/temp_dir.h"

namespace rovis::classify {
namespace {

TEST(Classifier, PaperCoefficientsAreDefaults) {
  const ClassifierOptions o;
  EXPECT_DOUBLE_EQ(o.a1, 0.03);
  EXPECT_DOUBLE_EQ(o.b1, 0.9);
  EXPECT_DOUBLE_EQ(o.c1, 1.1);
  EXPECT_DOUBLE_EQ(o.a2, 0.01);
  EXPECT_DOUBLE_EQ(o.b2, 0.7);
  EXPECT_DOUBLE_EQ(o.c2, 2.5);
}

TEST(Classifier, MinimumDistanceRule) {
  const ClassifierOptions o;
  // At the positive mean: D_pos = 0, a book (the paper's literal "D_pos > D_neg" would reject it).
  Decision d = classify({0.03, 0.9, 1.1}, o);
  EXPECT_TRUE(d.is_book);
  EXPECT_DOUBLE_EQ(d.d_pos, 0.0);
  EXPECT_NEAR(d.confidence, 1.0, 1e-12);
  d = classify({0.01, 0.7, 2.5}, o);
  EXPECT_FALSE(d.is_book);
  // Eq. (4) by hand for one point.
  d = classify({0.05, 0.5, 2.0}, o);
  EXPECT_NEAR(d.d_pos, std::sqrt(0.02 * 0.02 + 0.4 * 0.4 + 0.9 * 0.9), 1e-12);
  EXPECT_NEAR(d.d_neg, std::sqrt(0.04 * 0.04 + 0.2 * 0.2 + 0.5 * 0.5), 1e-12);
  EXPECT_FALSE(d.is_book);
}

TEST(Classifier, FeaturesOfACandidate) {
  features::Candidate c;
  c.corners = {cv::Point2d(0, 0), {200, 0}, {200, 100}, {0, 100}};
  c.area_px = 20000;
  c.foreground_px = 550;
  c.background_px = 50;
  const BookFeatures f = computeFeatures(c, 400000);
  EXPECT_NEAR(f.area_ratio, 0.05, 1e-12);
  EXPECT_NEAR(f.aspect, 0.5, 1e-12);
  EXPECT_NEAR(f.pixel_ratio, 11.0, 1e-12);
}

TEST(Classifier, TrainingGivesClassMeans) {
  const ClassifierOptions o = train({{0.1, 0.8, 10}, {0.2, 0.6, 20}}, {{0.0, 0.2, 1}, {0.02, 0.4, 3}});
  EXPECT_NEAR(o.a1, 0.15, 1e-12);
  EXPECT_NEAR(o.b1, 0.7, 1e-12);
  EXPECT_NEAR(o.c1, 15, 1e-12);
  EXPECT_NEAR(o.a2, 0.01, 1e-12);
  EXPECT_NEAR(o.b2, 0.3, 1e-12);
  EXPECT_NEAR(o.c2, 2, 1e-12);
  EXPECT_TRUE(classify({0.15, 0.7, 14}, o).is_book);
  EXPECT_FALSE(classify({0.01, 0.3, 2.5}, o).is_book);
  EXPECT_THROW(train({}, {{0, 0, 0}}), Error);
}

TEST(Classifier, FileRoundTripAndBadFiles) {
  namespace fs = std::filesystem;
  const rovis::test::TempDir temp("cls");
  const fs::path& dir = temp.path();
  ClassifierOptions o;
  o.a1 = 0.12;
  o.c2 = 4.5;
  saveClassifier(o, (dir / "c.yml").string(), 10, 20);
  const ClassifierOptions r = loadClassifier((dir / "c.yml").string());
  EXPECT_DOUBLE_EQ(r.a1, 0.12);
  EXPECT_DOUBLE_EQ(r.c2, 4.5);
  EXPECT_THROW(loadClassifier((dir / "missing.yml").string()), Error);
  std::ofstream(dir / "bad.yml") << "%YAML:1.0\n---\na1: 0.1\n";
  try {
    loadClassifier((dir / "bad.yml").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCorruptFile);
    EXPECT_NE(std::string(e.what()).find("b1"), std::string::npos);
  }
  std::ofstream(dir / "same.yml") << "%YAML:1.0\n---\na1: 1.\nb1: 1.\nc1: 1.\na2: 1.\nb2: 1.\nc2: 1.\n";
  EXPECT_THROW(loadClassifier((dir / "same.yml").string()), Error);
}

}  // namespace
}  // namespace rovis::classify
