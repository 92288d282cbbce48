#include "vtk_desk/vtk_desk_textures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace rovis::testing::vtk_tex {
namespace {

cv::Scalar to255(const cv::Scalar& a) { return a * 255.0; }

// A colour from hue (degrees), saturation and value, as linear albedo (BGR).
cv::Scalar hsv(double h, double s, double v) {
  cv::Mat3f px(1, 1, cv::Vec3f(static_cast<float>(h), static_cast<float>(s), static_cast<float>(v)));
  cv::Mat3f bgr;
  cv::cvtColor(px, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3f c = bgr(0, 0);
  // HSV values are display values: to linear reflectance.
  return {std::pow(c[0], 2.2), std::pow(c[1], 2.2), std::pow(c[2], 2.2)};
}

void grain(cv::Mat* img, double sigma, uint64_t seed) {
  cv::Mat n(img->size(), CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat f;
  img->convertTo(f, CV_32FC3);
  std::vector<cv::Mat> ch;
  cv::split(f, ch);
  for (auto& c : ch) c = c.mul(1.0f + n);
  cv::merge(ch, f);
  f.convertTo(*img, CV_8UC3);
}

void fitText(cv::Mat* img, const std::string& text, cv::Rect box, int font, const cv::Scalar& ink,
             int thickness) {
  if (text.empty() || box.width < 4 || box.height < 4) return;
  int base = 0;
  const cv::Size s1 = cv::getTextSize(text, font, 1.0, thickness, &base);
  const double scale = std::min(box.width / double(s1.width), box.height / double(s1.height + base));
  const cv::Size s = cv::getTextSize(text, font, scale, thickness, &base);
  const cv::Point org(box.x + (box.width - s.width) / 2, box.y + (box.height + s.height) / 2);
  cv::putText(*img, text, org, font, scale, to255(ink), thickness, cv::LINE_AA);
}

}  // namespace

CoverLook coverLook(uint64_t seed) {
  cv::RNG rng(seed * 7919 + 17);
  CoverLook l;
  const double h = rng.uniform(0.0, 360.0);
  l.style = rng.uniform(0, 4);
  const double v = l.style == 3 ? rng.uniform(0.80, 0.95) : rng.uniform(0.15, 0.90);
  l.base = hsv(h, l.style == 3 ? rng.uniform(0.0, 0.15) : rng.uniform(0.15, 0.90), v);
  l.accent = hsv(std::fmod(h + rng.uniform(60.0, 300.0), 360.0), rng.uniform(0.3, 1.0),
                 rng.uniform(0.2, 1.0));
  l.ink = v > 0.55 ? hsv(rng.uniform(0.0, 360.0), rng.uniform(0.0, 0.6), rng.uniform(0.05, 0.3))
                   : hsv(rng.uniform(0.0, 360.0), rng.uniform(0.0, 0.3), rng.uniform(0.85, 1.0));
  l.glossy = rng.uniform(0.0, 1.0) < 0.5;
  return l;
}

cv::Mat cover(const CoverLook& look, const std::string& title, cv::Size size, uint64_t seed) {
  cv::RNG rng(seed * 104729 + 3);
  const int W = size.width, H = size.height;
  cv::Mat img(size, CV_8UC3, to255(look.base));
  const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_TRIPLEX,
                       cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_COMPLEX_SMALL};
  const int font = fonts[rng.uniform(0, 5)];
  auto picture = [&](cv::Rect r) {
    // A "photograph": a smooth two-colour gradient with blurred blobs of other colours.
    cv::Mat p(r.size(), CV_32FC3);
    const cv::Scalar a = hsv(rng.uniform(0.0, 360.0), rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9));
    const cv::Scalar b = hsv(rng.uniform(0.0, 360.0), rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9));
    for (int y = 0; y < p.rows; ++y) {
      const double t = double(y) / std::max(1, p.rows - 1);
      p.row(y).setTo(a * (1 - t) + b * t);
    }
    const int blobs = rng.uniform(3, 12);
    for (int k = 0; k < blobs; ++k) {
      const cv::Point c(rng.uniform(0, p.cols), rng.uniform(0, p.rows));
      const cv::Size ax(rng.uniform(3, std::max(4, p.cols / 3)), rng.uniform(3, std::max(4, p.rows / 3)));
      cv::ellipse(p, c, ax, rng.uniform(0.0, 180.0), 0, 360,
                  hsv(rng.uniform(0.0, 360.0), rng.uniform(0.0, 1.0), rng.uniform(0.05, 1.0)), -1,
                  cv::LINE_AA);
    }
    cv::GaussianBlur(p, p, {0, 0}, rng.uniform(0.5, 4.0));
    p.convertTo(img(r), CV_8UC3, 255.0);
  };
  const int m = std::max(2, W / 12);
  switch (look.style) {
    case 0: {  // a band across the cover
      const int y0 = rng.uniform(H / 5, H / 2), bh = rng.uniform(H / 8, H / 3);
      cv::rectangle(img, cv::Rect(0, y0, W, std::min(bh, H - y0)), to255(look.accent), -1);
      fitText(&img, title, cv::Rect(m, y0 + bh / 6, W - 2 * m, bh * 2 / 3), font, look.ink, 2);
      break;
    }
    case 1: {  // a picture over most of the cover, the title above it
      const cv::Rect r(m, H / 4, W - 2 * m, H * 2 / 3 - m);
      picture(r);
      fitText(&img, title, cv::Rect(m, m / 2, W - 2 * m, H / 4 - m), font, look.ink, 2);
      break;
    }
    case 2: {  // a printed frame with the title inside
      const int inset = rng.uniform(m / 2, m + 1);
      cv::rectangle(img, cv::Rect(inset, inset, W - 2 * inset, H - 2 * inset), to255(look.accent),
                    std::max(1, W / 80), cv::LINE_AA);
      fitText(&img, title, cv::Rect(2 * m, H / 3, W - 4 * m, H / 6), font, look.ink, 2);
      fitText(&img, "A. Author", cv::Rect(3 * m, H * 2 / 3, W - 6 * m, H / 14), font, look.ink, 1);
      break;
    }
    default: {  // a light cover with a picture in the middle
      const cv::Rect r(W / 6, H / 3, W * 2 / 3, H / 3);
      picture(r);
      fitText(&img, title, cv::Rect(m, H / 12, W - 2 * m, H / 6), font, look.ink, 2);
      break;
    }
  }
  grain(&img, 0.02, seed + 1);
  return img;
}

cv::Mat pages(const CoverLook& look, cv::Size size, double board_fraction, uint64_t seed) {
  cv::RNG rng(seed * 31 + 5);
  cv::Mat img(size, CV_8UC3);
  const cv::Scalar paper = hsv(rng.uniform(35.0, 50.0), rng.uniform(0.05, 0.2), rng.uniform(0.85, 0.95));
  const int board = std::max(1, static_cast<int>(std::lround(board_fraction * size.height)));
  for (int y = 0; y < size.height; ++y) {
    cv::Scalar c = paper * rng.uniform(0.85, 1.0);
    if (y < board || y >= size.height - board) c = look.base;
    img.row(y).setTo(to255(c));
  }
  grain(&img, 0.03, seed + 2);
  return img;
}

cv::Mat spine(const CoverLook& look, const std::string& title, cv::Size size) {
  cv::Mat img(size, CV_8UC3, to255(look.base));
  fitText(&img, title, cv::Rect(size.width / 8, size.height / 5, size.width * 3 / 4, size.height * 3 / 5),
          cv::FONT_HERSHEY_SIMPLEX, look.ink, 1);
  return img;
}

cv::Mat deskTop(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed * 613 + 11);
  const int kind = rng.uniform(0, 3);
  cv::Mat img(size, CV_32FC3);
  if (kind == 2) {  // grey-green laminate with fine speckle
    const cv::Scalar base = hsv(rng.uniform(80.0, 200.0), rng.uniform(0.02, 0.15), rng.uniform(0.45, 0.7));
    img.setTo(base);
    cv::Mat n(size, CV_32FC1);
    rng.fill(n, cv::RNG::NORMAL, 0, 0.04);
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    for (auto& c : ch) c = c.mul(1.0f + n);
    cv::merge(ch, img);
  } else {  // wood: grain along the rows (the desk's depth), slow rings and fine streaks
    const cv::Scalar base = hsv(rng.uniform(20.0, 38.0), rng.uniform(0.35, 0.7),
                                kind == 0 ? rng.uniform(0.55, 0.8) : rng.uniform(0.3, 0.5));
    cv::Mat streak(1, size.width, CV_32FC1);
    rng.fill(streak, cv::RNG::NORMAL, 0, 1.0);
    cv::GaussianBlur(streak, streak, {0, 0}, 1.5);
    const double f1 = rng.uniform(0.01, 0.03), f2 = rng.uniform(0.002, 0.006);
    for (int y = 0; y < size.height; ++y) {
      const double wob = 30.0 * std::sin(y * f2 + 1.3);
      for (int x = 0; x < size.width; ++x) {
        const int xs = std::clamp(static_cast<int>(x + wob * 0.2), 0, size.width - 1);
        const double ring = 0.5 + 0.5 * std::sin((x + wob) * f1);
        const double g = 1.0 + 0.10 * (ring - 0.5) + 0.05 * streak.at<float>(0, xs);
        img.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(base[0] * g), static_cast<float>(base[1] * g),
                                            static_cast<float>(base[2] * g));
      }
    }
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC3, 255.0);
  return out;
}

cv::Mat sheet(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed * 977 + 1);
  cv::Mat img(size, CV_8UC3, cv::Scalar::all(0.88 * 255));
  const int m = size.width / 8, lh = std::max(3, size.height / 45);
  for (int y = m; y + lh < size.height - m; y += 2 * lh) {
    if (rng.uniform(0.0, 1.0) < 0.15) continue;  // paragraph break
    const int len = rng.uniform(size.width / 2, size.width - 2 * m);
    cv::rectangle(img, cv::Rect(m, y, len, lh * 2 / 3), cv::Scalar::all(0.12 * 255), -1);
  }
  cv::GaussianBlur(img, img, {0, 0}, 0.7);
  return img;
}

cv::Mat floorTexture(cv::Size size, uint64_t seed) {
  cv::Mat n(size, CV_32FC1);
  cv::RNG rng(seed * 3 + 7);
  rng.fill(n, cv::RNG::NORMAL, 0.12, 0.03);
  cv::GaussianBlur(n, n, {0, 0}, 1.0);
  cv::Mat img;
  cv::Mat ch[] = {n * 1.1, n, n * 0.9};
  cv::merge(ch, 3, img);
  img.convertTo(img, CV_8UC3, 255.0);
  return img;
}

cv::Mat marker(int id, int side_px) {
  const int paper = static_cast<int>(std::lround(1.25 * side_px));
  cv::Mat img(paper, paper, CV_8UC1, cv::Scalar(0.85 * 255));
  cv::Mat m;
  cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), id, side_px, m, 1);
  const int o = (paper - side_px) / 2;
  // Printed black is not black: about 4 % reflectance.
  cv::Mat ink = m * (0.85 - 0.04) + 0.04 * 255;
  ink.copyTo(img(cv::Rect(o, o, side_px, side_px)));
  cv::Mat out;
  cv::cvtColor(img, out, cv::COLOR_GRAY2BGR);
  return out;
}

}  // namespace rovis::testing::vtk_tex
