#include "classify/min_distance_classifier.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "common/file_storage.h"

namespace rovis::classify {

BookFeatures computeFeatures(const features::Candidate& c, double roi_area_px) {
  const auto& q = c.corners;
  const double w = 0.5 * (cv::norm(q[1] - q[0]) + cv::norm(q[2] - q[3]));
  const double h = 0.5 * (cv::norm(q[2] - q[1]) + cv::norm(q[3] - q[0]));
  BookFeatures f;
  f.area_ratio = roi_area_px > 0 ? c.area_px / roi_area_px : 0.0;
  f.aspect = std::max(w, h) > 0 ? std::min(w, h) / std::max(w, h) : 0.0;
  f.pixel_ratio = static_cast<double>(c.foreground_px) / std::max(1, c.background_px);
  return f;
}

void ClassifierOptions::check() const {
  for (double v : {a1, b1, c1, a2, b2, c2})
    if (!std::isfinite(v)) throw Error(ErrorCode::kBadArgument, "classifier means must be finite");
  if (a1 == a2 && b1 == b2 && c1 == c2)
    throw Error(ErrorCode::kBadArgument, "classifier positive and negative means are identical");
}

Decision classify(const BookFeatures& f, const ClassifierOptions& o) {
  Decision d;
  d.d_pos = std::sqrt(std::pow(f.area_ratio - o.a1, 2) + std::pow(f.aspect - o.b1, 2) +
                      std::pow(f.pixel_ratio - o.c1, 2));
  d.d_neg = std::sqrt(std::pow(f.area_ratio - o.a2, 2) + std::pow(f.aspect - o.b2, 2) +
                      std::pow(f.pixel_ratio - o.c2, 2));
  d.is_book = d.d_pos < d.d_neg;
  const double s = d.d_pos + d.d_neg;
  d.confidence = s > 0 ? (d.d_neg - d.d_pos) / s : 0.0;
  return d;
}

ClassifierOptions train(const std::vector<BookFeatures>& pos, const std::vector<BookFeatures>& neg) {
  if (pos.empty() || neg.empty())
    throw Error(ErrorCode::kBadArgument,
                "training needs at least one positive and one negative sample");
  auto mean = [](const std::vector<BookFeatures>& v, double* a, double* b, double* c) {
    *a = *b = *c = 0;
    for (const auto& f : v) *a += f.area_ratio, *b += f.aspect, *c += f.pixel_ratio;
    *a /= v.size(), *b /= v.size(), *c /= v.size();
  };
  ClassifierOptions o;
  mean(pos, &o.a1, &o.b1, &o.c1);
  mean(neg, &o.a2, &o.b2, &o.c2);
  o.check();
  return o;
}

ClassifierOptions loadClassifier(const std::string& path) {
  cv::FileStorage fs = openForReading(path, "classifier");
  ClassifierOptions o;
  double* fields[] = {&o.a1, &o.b1, &o.c1, &o.a2, &o.b2, &o.c2};
  const char* names[] = {"a1", "b1", "c1", "a2", "b2", "c2"};
  for (int i = 0; i < 6; ++i) {
    const cv::FileNode n = fs[names[i]];
    if (n.empty() || !(n.isReal() || n.isInt()))
      throw Error(ErrorCode::kCorruptFile,
                  path + ": missing or non-numeric classifier key '" + names[i] + "'");
    *fields[i] = static_cast<double>(n);
  }
  try {
    o.check();
  } catch (const Error& e) {
    throw Error(ErrorCode::kCorruptFile, path + ": " + e.what());
  }
  return o;
}

void saveClassifier(const ClassifierOptions& o, const std::string& path, int n_pos, int n_neg) {
  cv::FileStorage fs = openForWriting(path, "classifier");
  fs << "a1" << o.a1 << "b1" << o.b1 << "c1" << o.c1 << "a2" << o.a2 << "b2" << o.b2 << "c2"
     << o.c2 << "positive_samples" << n_pos << "negative_samples" << n_neg;
}

}  // namespace rovis::classify
