// truth.json: the ground truth of one rendered pair.
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

using nlohmann::json;

json pt(const cv::Point2d& p) { return json::array({p.x, p.y}); }
json pt(const cv::Vec3d& p) { return json::array({p[0], p[1], p[2]}); }

template <class Array>
json pts(const Array& a) {
  json j = json::array();
  for (const auto& p : a) j.push_back(pt(p));
  return j;
}

cv::Point2d toPoint2(const json& j) {
  if (!j.is_array() || j.size() != 2) throw std::runtime_error("expected [x, y]");
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}

cv::Vec3d toPoint3(const json& j) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error("expected [x, y, z]");
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// Reads key `k` of object `j`, naming it in the error.
const json& field(const json& j, const char* k) {
  if (!j.is_object())
    throw std::runtime_error(std::string("expected an object holding '") + k + "'");
  auto it = j.find(k);
  if (it == j.end()) throw std::runtime_error(std::string("missing key '") + k + "'");
  return *it;
}

template <size_t N>
std::array<cv::Point2d, N> points2(const json& j, const char* k) {
  const json& a = field(j, k);
  if (!a.is_array() || a.size() != N)
    throw std::runtime_error(std::string("'") + k + "' needs " + std::to_string(N) + " points");
  std::array<cv::Point2d, N> out;
  for (size_t i = 0; i < N; ++i) out[i] = toPoint2(a[i]);
  return out;
}

Corners3 points3(const json& j, const char* k) {
  const json& a = field(j, k);
  if (!a.is_array() || a.size() != 4)
    throw std::runtime_error(std::string("'") + k + "' needs 4 points");
  Corners3 out;
  for (size_t i = 0; i < 4; ++i) out[i] = toPoint3(a[i]);
  return out;
}

}  // namespace

void writeTruthJson(const SceneTruth& t, const std::string& path) {
  json j;
  j["seed"] = t.seed;
  j["lux"] = t.lux;
  j["daylight_fraction"] = t.daylight_fraction;
  j["clutter_count"] = t.clutter_count;
  json books = json::array();
  for (const auto& b : t.books) {
    json o;
    o["id"] = b.id;
    o["title"] = b.title;
    o["corners_world"] = pts(b.corners_world);
    o["corners_left"] = pts(b.corners_left);
    o["corners_right"] = pts(b.corners_right);
    o["centre"] = pt(b.centre);
    o["yaw_deg"] = b.yaw_deg;
    o["thickness_m"] = b.thickness_m;
    o["occluded_left"] = b.occluded_left;
    o["occluded_right"] = b.occluded_right;
    o["in_image_left"] = b.in_image_left;
    o["in_image_right"] = b.in_image_right;
    o["stacked"] = b.stacked;
    books.push_back(o);
  }
  j["books"] = books;
  j["marker_left"] = pts(t.marker_left);
  j["marker_right"] = pts(t.marker_right);
  j["marker_world"] = pts(t.marker_world);
  std::ofstream f(path);
  if (!f) throw Error(ErrorCode::kFileNotFound, "cannot write truth file '" + path + "'");
  f << j.dump(2) << '\n';
  if (!f) throw Error(ErrorCode::kFileNotFound, "failed writing truth file '" + path + "'");
}

SceneTruth readTruthJson(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorCode::kFileNotFound, "cannot open truth file '" + path + "'");
  json j;
  try {
    j = json::parse(f);
  } catch (const std::exception& e) {
    throw Error(ErrorCode::kCorruptFile,
                "truth file '" + path + "' is not valid JSON: " + e.what());
  }
  try {
    SceneTruth t;
    t.seed = field(j, "seed").get<uint64_t>();
    t.lux = field(j, "lux").get<double>();
    t.daylight_fraction = field(j, "daylight_fraction").get<double>();
    if (j.contains("clutter_count")) t.clutter_count = j["clutter_count"].get<int>();
    const json& books = field(j, "books");
    if (!books.is_array()) throw std::runtime_error("'books' must be an array");
    for (const json& o : books) {
      BookTruth b;
      b.id = field(o, "id").get<int>();
      b.title = field(o, "title").get<std::string>();
      b.corners_world = points3(o, "corners_world");
      b.corners_left = points2<4>(o, "corners_left");
      b.corners_right = points2<4>(o, "corners_right");
      b.centre = toPoint3(field(o, "centre"));
      b.yaw_deg = field(o, "yaw_deg").get<double>();
      b.thickness_m = field(o, "thickness_m").get<double>();
      b.occluded_left = field(o, "occluded_left").get<double>();
      b.occluded_right = field(o, "occluded_right").get<double>();
      if (o.contains("in_image_left")) b.in_image_left = o["in_image_left"].get<double>();
      if (o.contains("in_image_right")) b.in_image_right = o["in_image_right"].get<double>();
      b.stacked = field(o, "stacked").get<bool>();
      t.books.push_back(b);
    }
    t.marker_left = points2<4>(j, "marker_left");
    t.marker_right = points2<4>(j, "marker_right");
    t.marker_world = points3(j, "marker_world");
    return t;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(ErrorCode::kCorruptFile, "truth file '" + path + "': " + e.what());
  }
}

}  // namespace rovis::sim
