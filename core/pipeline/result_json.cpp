#include "pipeline/result_json.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.h"

namespace rovis::pipeline {
namespace {

nlohmann::json quadJson(const Quad& q) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : q) a.push_back({p.x, p.y});
  return a;
}

nlohmann::json header(const cv::Size& size, const ImageRoi& roi, const ChainOptions& o) {
  nlohmann::json j;
  j["image_size"] = {size.width, size.height};
  j["thresholds"] = {{"canny_high", o.boundary.canny_high}, {"hough", o.boundary.hough_threshold}};
  j["roi"] = {roi.rect.x, roi.rect.y, roi.rect.width, roi.rect.height};
  return j;
}

}  // namespace

nlohmann::json toJson(const StereoResult& r, const cv::Size& size, const ChainOptions& o) {
  nlohmann::json j = header(size, r.left.roi, o);
  j["roi_right"] = {r.right.roi.rect.x, r.right.roi.rect.y, r.right.roi.rect.width,
                    r.right.roi.rect.height};
  if (r.desk_plane)
    j["desk_plane"] = {{"normal", {r.desk_plane->n[0], r.desk_plane->n[1], r.desk_plane->n[2]}},
                       {"d", r.desk_plane->d}};
  else
    j["desk_plane"] = nullptr;
  j["desk_source"] = deskSourceName(r.desk_source);
  j["lines"] = {r.left.segmentation.lines.size(), r.right.segmentation.lines.size()};
  j["candidates"] = {r.left.candidates.size(), r.right.candidates.size()};
  j["dropped_parts_left"] = nlohmann::json::array();
  for (const Quad& q : r.dropped_parts_left) j["dropped_parts_left"].push_back(quadJson(q));
  j["books"] = nlohmann::json::array();
  for (const auto& b : r.books) {
    nlohmann::json w = nlohmann::json::array();
    for (const auto& X : b.corners_world) w.push_back({X[0], X[1], X[2]});
    nlohmann::json jb = {
        {"id", b.id},
        {"corners_left", quadJson(b.corners_left)},
        {"corners_right", quadJson(b.corners_right)},
        {"corners_world", w},
        {"position", {b.frame.origin[0], b.frame.origin[1], b.frame.origin[2]}},
        {"euler_deg", {b.frame.phi_deg, b.frame.theta_deg, b.frame.psi_deg}},
        {"size_m", {b.frame.width_m, b.frame.height_m}},
        {"confidence", b.confidence},
        {"epipolar_px", b.epipolar_px},
        {"reprojection_px", b.reprojection_px},
        {"ncc", b.ncc},
        {"under_another", b.under_another}};
    jb["height_above_desk_m"] = b.height_above_desk_m ? nlohmann::json(*b.height_above_desk_m)
                                                      : nlohmann::json(nullptr);
    j["books"].push_back(jb);
  }
  return j;
}

nlohmann::json toJson(const ViewResult& v, const cv::Size& size, const ChainOptions& o) {
  nlohmann::json j = header(size, v.roi, o);
  j["lines"] = v.segmentation.lines.size();
  j["candidates"] = v.candidates.size();
  j["books"] = nlohmann::json::array();
  int id = 0;
  for (const auto& b : v.books)
    j["books"].push_back({{"id", id++},
                          {"corners_left", quadJson(b.corners)},
                          {"confidence", b.decision.confidence},
                          {"features",
                           {{"area_ratio", b.features.area_ratio},
                            {"aspect", b.features.aspect},
                            {"pixel_ratio", b.features.pixel_ratio}}}});
  return j;
}

void writeJsonFile(const nlohmann::json& j, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw Error(ErrorCode::kFileNotFound, "cannot write " + path);
    f << j.dump(2) << "\n";
    if (!f) throw Error(ErrorCode::kFileNotFound, "cannot write " + path);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(ErrorCode::kFileNotFound, "cannot write " + path);
  }
}

}  // namespace rovis::pipeline
