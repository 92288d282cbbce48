// truth.json round trip and error handling.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "sim/desk_scene.h"
#include "../../support/temp_dir.h"

namespace rovis::sim {
namespace {

namespace fs = std::filesystem;

SceneTruth sampleTruth() {
  RigOptions rig;
  rig.image_size = {320, 240};
  rig.focal_px = 256;
  CameraSettings cs;
  cs.supersampling = 1;
  Illumination light;
  light.lux = 123.5;
  light.daylight_fraction = 0.25;
  return renderStereo(generateScene(12), rig, light, cs).truth;
}

ErrorCode codeOf(const std::string& path, std::string* message = nullptr) {
  try {
    readTruthJson(path);
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.code();
  }
  ADD_FAILURE() << "no exception for " << path;
  return ErrorCode::kDevice;
}

TEST(SimTruthJson, RoundTrip) {
  const SceneTruth t = sampleTruth();
  ASSERT_FALSE(t.books.empty());
  const rovis::test::TempDir temp("sim");
  const std::string path = temp.file("truth.json");
  writeTruthJson(t, path);
  const SceneTruth u = readTruthJson(path);
  EXPECT_EQ(u.seed, t.seed);
  EXPECT_DOUBLE_EQ(u.lux, 123.5);
  EXPECT_DOUBLE_EQ(u.daylight_fraction, 0.25);
  EXPECT_EQ(u.clutter_count, t.clutter_count);
  ASSERT_EQ(u.books.size(), t.books.size());
  for (size_t i = 0; i < t.books.size(); ++i) {
    const BookTruth &a = t.books[i], &b = u.books[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.title, b.title);
    EXPECT_EQ(a.corners_world, b.corners_world);  // nlohmann writes doubles round-trip exact
    EXPECT_EQ(a.corners_left, b.corners_left);
    EXPECT_EQ(a.corners_right, b.corners_right);
    EXPECT_EQ(a.centre, b.centre);
    EXPECT_EQ(a.yaw_deg, b.yaw_deg);
    EXPECT_EQ(a.thickness_m, b.thickness_m);
    EXPECT_EQ(a.occluded_left, b.occluded_left);
    EXPECT_EQ(a.occluded_right, b.occluded_right);
    EXPECT_EQ(a.in_image_left, b.in_image_left);
    EXPECT_EQ(a.in_image_right, b.in_image_right);
    EXPECT_EQ(a.stacked, b.stacked);
  }
  EXPECT_EQ(u.marker_left, t.marker_left);
  EXPECT_EQ(u.marker_right, t.marker_right);
  EXPECT_EQ(u.marker_world, t.marker_world);
}

TEST(SimTruthJson, BadFilesThrowNamedErrors) {
  std::string msg;
  const rovis::test::TempDir temp("sim");
  const std::string missing = temp.file("does_not_exist.json");
  EXPECT_EQ(codeOf(missing, &msg), ErrorCode::kFileNotFound);
  EXPECT_NE(msg.find(missing), std::string::npos);

  const std::string garbage = temp.file("garbage.json");
  std::ofstream(garbage) << "{ this is not json ]";
  EXPECT_EQ(codeOf(garbage, &msg), ErrorCode::kCorruptFile);
  EXPECT_NE(msg.find(garbage), std::string::npos);

  const std::string no_books = temp.file("no_books.json");
  std::ofstream(no_books) << R"({"seed": 1, "lux": 500, "daylight_fraction": 0,
      "marker_left": [[0,0],[1,0],[1,1],[0,1]], "marker_right": [[0,0],[1,0],[1,1],[0,1]],
      "marker_world": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]})";
  EXPECT_EQ(codeOf(no_books, &msg), ErrorCode::kCorruptFile);
  EXPECT_NE(msg.find("books"), std::string::npos);
  EXPECT_NE(msg.find(no_books), std::string::npos);

  // A book with a wrong type and a truncated corner list.
  const SceneTruth t = sampleTruth();
  const std::string path = temp.file("bad_book.json");
  writeTruthJson(t, path);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const size_t pos = text.find("\"stacked\": ");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 11, "\"stacked\": \"maybe\", \"x\": ");
  std::ofstream(path) << text;
  EXPECT_EQ(codeOf(path), ErrorCode::kCorruptFile);
  std::ofstream(path) << "[1, 2, 3]";
  EXPECT_EQ(codeOf(path), ErrorCode::kCorruptFile);
  std::ofstream(path) << "";
  EXPECT_EQ(codeOf(path), ErrorCode::kCorruptFile);

  EXPECT_THROW(writeTruthJson(t, "/nonexistent_dir_rovis/truth.json"), Error);
}

}  // namespace
}  // namespace rovis::sim
