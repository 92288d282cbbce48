// PNG plots of the evaluation, drawn with OpenCV's primitives (no plotting library): errors
// against illumination on a log axis (the paper's Fig. 12 for all books at once) and the detection
// rate per illumination band as bars.
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "eval/evaluation_report.h"

namespace rovis::eval {
namespace {

const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(225, 225, 225), kAxis(60, 60, 60),
    kBandLine(150, 150, 150);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar methodColour(const std::string& name, int index) {
  static const std::map<std::string, cv::Scalar> fixed = {{"open", {40, 40, 210}},     // red
                                                          {"median", {200, 120, 20}},  // blue
                                                          {"otsu", {30, 150, 30}},     // green
                                                          {kClosedLoopName, {20, 20, 20}}};
  static const cv::Scalar spare[] = {{160, 40, 160}, {0, 140, 230}, {140, 140, 0}};
  auto it = fixed.find(name);
  return it != fixed.end() ? it->second : spare[index % 3];
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar colour,
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}
cv::Size textSize(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base);
}
// Text centred horizontally on `x`, baseline at `y`.
void centred(cv::Mat& img, const std::string& s, int x, int y, double scale, cv::Scalar c,
             int thickness = 1) {
  text(img, s, {x - textSize(s, scale, thickness).width / 2, y}, scale, c, thickness);
}
// Text rotated by 90 degrees (reading upwards), centred on `centre`.
void vertical(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  const cv::Size sz = textSize(s, scale);
  cv::Mat strip(sz.height + 8, sz.width + 4, CV_8UC3, kWhite), up;
  text(strip, s, {2, sz.height + 2}, scale, kBlack);
  cv::rotate(strip, up, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect r(centre.x - up.cols / 2, centre.y - up.rows / 2, up.cols, up.rows);
  if ((r & cv::Rect(0, 0, img.cols, img.rows)) == r) up.copyTo(img(r));
}

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A step of 1, 2 or 5 times a power of ten giving about `ticks` intervals over `range`.
double niceStep(double range, int ticks) {
  const double raw = range / ticks, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

struct Frame {
  cv::Rect area;                            // plot area in the image
  double lx0 = 0, lx1 = 1, y0 = 0, y1 = 1;  // log10(lux) and value ranges
  int x(double lux) const {
    return area.x +
           static_cast<int>(std::lround((std::log10(lux) - lx0) / (lx1 - lx0) * area.width));
  }
  int y(double v) const {
    return area.y + area.height - static_cast<int>(std::lround((v - y0) / (y1 - y0) * area.height));
  }
};

void dashedVertical(cv::Mat& img, int x, int top, int bottom, cv::Scalar c) {
  for (int y = top; y < bottom; y += 10) cv::line(img, {x, y}, {x, std::min(y + 5, bottom)}, c, 1);
}

// Scatter of one value per matched book against illumination, per method, with bin means.
cv::Mat errorPlot(const EvaluationRun& run, const std::string& title, const std::string& y_label,
                  double (*value)(const BookRow&)) {
  cv::Mat img(640, 1120, CV_8UC3, kWhite);
  Frame f;
  f.area = cv::Rect(100, 70, 800, 480);
  f.lx0 = std::log10(run.sweep.min_lux);
  f.lx1 = std::log10(run.sweep.max_lux);
  if (f.lx1 - f.lx0 < 0.05) f.lx0 -= 0.05, f.lx1 += 0.05;  // a sweep at one illumination

  std::vector<double> all;
  for (const BookRow& b : run.books)
    if (b.matched) all.push_back(value(b));
  std::sort(all.begin(), all.end());
  // The axis covers 98 % of the points; the rest are marked at its top, so that a few wild
  // reconstructions do not flatten everyone else's errors.
  double top = all.empty() ? 1.0 : all[static_cast<size_t>(0.98 * (all.size() - 1))] * 1.15;
  if (!all.empty() && all.back() <= 1.5 * top) top = all.back();  // nothing wild: show all
  top = std::max(top, 1e-3);
  const double step = niceStep(top, 6);
  f.y1 = std::ceil(top / step) * step;

  // Grid, ticks and labels.
  for (double v = 0; v <= f.y1 + 1e-9; v += step) {
    const int y = f.y(v);
    cv::line(img, {f.area.x, y}, {f.area.br().x, y}, kGrid, 1);
    const std::string s = label(v);
    text(img, s, {f.area.x - 10 - textSize(s, 0.5).width, y + 5}, 0.5, kBlack);
  }
  for (int e = static_cast<int>(std::floor(f.lx0)); e <= static_cast<int>(std::ceil(f.lx1)); ++e)
    for (int m = 1; m <= 9; ++m) {
      const double lux = m * std::pow(10.0, e), lx = std::log10(lux);
      if (lx < f.lx0 - 1e-9 || lx > f.lx1 + 1e-9) continue;
      const int x = f.x(lux);
      const bool major = m == 1 || m == 2 || m == 5;
      cv::line(img, {x, f.area.y}, {x, f.area.br().y}, major ? kGrid : cv::Scalar(242, 242, 242),
               1);
      cv::line(img, {x, f.area.br().y}, {x, f.area.br().y + (major ? 8 : 4)}, kAxis, 1);
      if (major) centred(img, label(lux), x, f.area.br().y + 26, 0.5, kBlack);
    }
  for (const Band& b : illuminationBands()) {
    if (std::log10(b.lo_lux) > f.lx0 + 1e-9 && std::log10(b.lo_lux) < f.lx1)
      dashedVertical(img, f.x(b.lo_lux), f.area.y, f.area.br().y, kBandLine);
    const double lo = std::max(std::log10(b.lo_lux), f.lx0),
                 hi = std::min(std::log10(b.hi_lux), f.lx1);
    if (hi > lo)
      centred(img, b.name, f.x(std::pow(10.0, 0.5 * (lo + hi))), f.area.y + 18, 0.5, kBandLine);
  }

  // Points (translucent, so that the methods show through each other), then the bin means.
  constexpr int kBins = 12;
  int above = 0;
  double above_max = 0;
  int legend_y = f.area.y + 10;
  for (size_t mi = 0; mi < run.methods.size(); ++mi) {
    const std::string& name = run.methods[mi];
    const cv::Scalar colour = methodColour(name, static_cast<int>(mi));
    cv::Mat layer = img.clone();
    std::vector<double> sum(kBins, 0);
    std::vector<int> count(kBins, 0);
    int n = 0;
    for (const BookRow& b : run.books) {
      if (b.method != name || !b.matched) continue;
      const double v = value(b);
      ++n;
      const int bin = std::clamp(
          static_cast<int>((std::log10(b.lux) - f.lx0) / (f.lx1 - f.lx0) * kBins), 0, kBins - 1);
      sum[bin] += v;
      ++count[bin];
      const int x = f.x(b.lux);
      if (v > f.y1) {
        ++above;
        above_max = std::max(above_max, v);
        const std::vector<cv::Point> tri = {
            {x, f.area.y - 1}, {x - 4, f.area.y + 6}, {x + 4, f.area.y + 6}};
        cv::fillConvexPoly(layer, tri, colour, cv::LINE_AA);
        continue;
      }
      cv::circle(layer, {x, f.y(v)}, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::addWeighted(layer, 0.45, img, 0.55, 0, img);
    std::vector<cv::Point> line;
    for (int k = 0; k < kBins; ++k) {
      if (count[k] < 3) continue;
      const double lx = f.lx0 + (k + 0.5) / kBins * (f.lx1 - f.lx0);
      line.push_back({f.x(std::pow(10.0, lx)), f.y(std::min(f.y1, sum[k] / count[k]))});
    }
    cv::polylines(img, line, false, colour, 2, cv::LINE_AA);
    for (const auto& p : line) cv::circle(img, p, 4, colour, cv::FILLED, cv::LINE_AA);
    // Legend entry.
    const int lx = f.area.br().x + 25;
    cv::line(img, {lx, legend_y}, {lx + 30, legend_y}, colour, 2, cv::LINE_AA);
    cv::circle(img, {lx + 15, legend_y}, 4, colour, cv::FILLED, cv::LINE_AA);
    text(img, name + " (" + std::to_string(n) + ")", {lx + 40, legend_y + 5}, 0.5, kBlack);
    legend_y += 26;
  }
  const int lx = f.area.br().x + 25;
  text(img, "dots: matched books", {lx, legend_y + 10}, 0.42, kAxis);
  text(img, "line: mean per bin", {lx, legend_y + 30}, 0.42, kAxis);
  text(img, "(n) books per method", {lx, legend_y + 50}, 0.42, kAxis);
  if (above) {
    text(img, "triangles: " + std::to_string(above) + " books", {lx, legend_y + 78}, 0.42, kAxis);
    text(img, "above the top axis", {lx, legend_y + 98}, 0.42, kAxis);
    text(img, "(largest " + label(std::round(above_max * 10) / 10) + ")", {lx, legend_y + 118},
         0.42, kAxis);
  }

  cv::rectangle(img, f.area, kAxis, 1);
  centred(img, title, img.cols / 2, 35, 0.7, kBlack, 2);
  centred(img, "illumination [lx], log scale", f.area.x + f.area.width / 2, f.area.br().y + 60,
          0.55, kBlack);
  vertical(img, y_label, {35, f.area.y + f.area.height / 2}, 0.55);
  return img;
}

}  // namespace

cv::Mat plotPositionError(const EvaluationRun& run) {
  return errorPlot(run, "3D position error against illumination", "3D position error [mm]",
                   [](const BookRow& b) { return 1000.0 * b.position_error_m; });
}

cv::Mat plotPsiError(const EvaluationRun& run) {
  return errorPlot(run, "Orientation error Psi_e against illumination", "|Psi_e| [deg]",
                   [](const BookRow& b) { return std::abs(b.psi_error_deg); });
}

cv::Mat plotDetectionRate(const std::vector<MethodSummary>& summaries) {
  cv::Mat img(560, 1120, CV_8UC3, kWhite);
  const cv::Rect area(90, 70, 820, 400);
  auto y = [&](double pct) {
    return area.br().y - static_cast<int>(std::lround(pct / 100.0 * area.height));
  };
  for (int v = 0; v <= 100; v += 10) {
    cv::line(img, {area.x, y(v)}, {area.br().x, y(v)}, kGrid, 1);
    const std::string s = std::to_string(v);
    text(img, s, {area.x - 10 - textSize(s, 0.5).width, y(v) + 5}, 0.5, kBlack);
  }
  const auto& bands = illuminationBands();
  const int groups = kBandCount + 1;
  const int group_w = area.width / groups;
  const int methods = std::max<int>(1, static_cast<int>(summaries.size()));
  const int bar_w = std::min(50, (group_w - 30) / methods);
  for (int g = 0; g < groups; ++g) {
    const int gx = area.x + g * group_w + (group_w - bar_w * methods) / 2;
    std::string name = g < kBandCount ? bands[g].name : "all";
    const std::string range = g < kBandCount
                                  ? "[" + label(bands[g].lo_lux) + ", " + label(bands[g].hi_lux) +
                                        (g + 1 < kBandCount ? ") lx" : "] lx")
                                  : "whole sweep";
    centred(img, name, area.x + g * group_w + group_w / 2, area.br().y + 25, 0.55, kBlack);
    centred(img, range, area.x + g * group_w + group_w / 2, area.br().y + 45, 0.42, kAxis);
    for (int m = 0; m < static_cast<int>(summaries.size()); ++m) {
      const Counts& c = g < kBandCount ? summaries[m].bands[g] : summaries[m].overall;
      if (!c.pairs) continue;
      const double pct = 100.0 * c.detectionRate();
      const cv::Rect bar(gx + m * bar_w + 2, y(pct), bar_w - 4, area.br().y - y(pct));
      cv::rectangle(img, bar, methodColour(summaries[m].method, m), cv::FILLED);
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.0f", pct);
      centred(img, buf, bar.x + bar.width / 2, bar.y - 6, 0.42, kBlack);
    }
    if (g) dashedVertical(img, area.x + g * group_w, area.y, area.br().y, kGrid);
  }
  int ly = area.y + 10;
  for (int m = 0; m < static_cast<int>(summaries.size()); ++m) {
    const int lx = area.br().x + 25;
    cv::rectangle(img, cv::Rect(lx, ly - 8, 24, 14), methodColour(summaries[m].method, m),
                  cv::FILLED);
    text(img, summaries[m].method, {lx + 34, ly + 5}, 0.5, kBlack);
    ly += 26;
  }
  cv::rectangle(img, area, kAxis, 1);
  centred(img, "Books found per illumination band", img.cols / 2, 35, 0.7, kBlack, 2);
  centred(img, "(found / required, books hidden < 30 % and inside both images)", img.cols / 2, 55,
          0.42, kAxis);
  vertical(img, "detection rate [%]", {35, area.y + area.height / 2}, 0.55);
  return img;
}

}  // namespace rovis::eval
