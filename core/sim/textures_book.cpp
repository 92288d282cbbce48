// Book textures: covers with pictures, titles, frames and blocks (edges that are not book
// borders), spines, and page sides with fine stripes.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/internal.h"
#include "sim/textures.h"

namespace rovis::sim::detail {
namespace {

cv::Scalar hsv(double h_deg, double s, double v) {
  h_deg = std::fmod(std::fmod(h_deg, 360.0) + 360.0, 360.0);
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h_deg / 60.0, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  const int k = static_cast<int>(h_deg / 60.0);
  switch (k) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  return cv::Scalar((b + m) * 255, (g + m) * 255, (r + m) * 255);
}

double luma(const cv::Scalar& c) { return 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]; }

// Dark (navy, maroon, black), saturated, or light (cream, pale) colours.
cv::Scalar randomColour(Rng& rng, int kind) {
  const double h = rng.uniform(0, 360);
  switch (kind) {
    case 0:
      return hsv(h, rng.uniform(0.3, 1.0), rng.uniform(0.08, 0.3));
    case 1:
      return hsv(h, rng.uniform(0.6, 1.0), rng.uniform(0.55, 0.92));
    default:
      return hsv(h, rng.uniform(0.03, 0.3), rng.uniform(0.78, 0.97));
  }
}

const int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX,
                      cv::FONT_HERSHEY_TRIPLEX, cv::FONT_HERSHEY_COMPLEX_SMALL};

// Draws `lines` centred in `box`, as large as fits.
void putTextFit(cv::Mat& img, const std::vector<std::string>& lines, const cv::Rect& box,
                const cv::Scalar& colour, int font, double weight = 1.6) {
  if (lines.empty() || box.width < 4 || box.height < 4) return;
  double scale = 1e9;
  int base = 0;
  for (const auto& l : lines) {
    const cv::Size s = cv::getTextSize(l, font, 1.0, 1, &base);
    scale = std::min(scale, box.width / static_cast<double>(std::max(1, s.width)));
  }
  const cv::Size s1 = cv::getTextSize("Ag", font, 1.0, 1, &base);
  const double line_h = (s1.height + base) * 1.25;
  scale = std::min(scale, box.height / (line_h * lines.size()));
  const int thick = std::max(1, static_cast<int>(std::lround(scale * weight)));
  const double lh = line_h * scale;
  double y = box.y + 0.5 * (box.height - lh * lines.size()) + s1.height * scale + 0.12 * lh;
  for (const auto& l : lines) {
    const cv::Size s = cv::getTextSize(l, font, scale, thick, &base);
    const int x = box.x + (box.width - s.width) / 2;
    cv::putText(img, l, cv::Point(x, static_cast<int>(y)), font, scale, colour, thick, cv::LINE_AA);
    y += lh;
  }
}

std::vector<std::string> splitTitle(const std::string& title, bool two_lines) {
  if (!two_lines) return {title};
  const size_t mid = title.size() / 2;
  size_t best = std::string::npos;
  for (size_t i = 0; i < title.size(); ++i) {
    if (title[i] == ' ' && (best == std::string::npos ||
                            std::abs(static_cast<long>(i) - static_cast<long>(mid)) <
                                std::abs(static_cast<long>(best) - static_cast<long>(mid))))
      best = i;
  }
  if (best == std::string::npos) return {title};
  return {title.substr(0, best), title.substr(best + 1)};
}

std::string authorLine(Rng& rng) {
  static const std::vector<std::string> names = {
      "Walker", "Moreau",   "Lindqvist", "Okafor", "Brandt",  "Ionescu", "Tanaka",   "Graeser",
      "Novak",  "Castillo", "Hughes",    "Petrov", "Schmidt", "Rossi",   "Nakamura", "Fischer"};
  std::string s(1, static_cast<char>('A' + rng.uniformInt(0, 25)));
  s += ". ";
  if (rng.chance(0.4)) s += std::string(1, static_cast<char>('A' + rng.uniformInt(0, 25))) + ". ";
  return s + rng.pick(names);
}

// Random gradient rectangles, ellipses and soft blobs.
void drawPicture(cv::Mat roi, Rng& rng) {
  if (roi.cols < 4 || roi.rows < 4) return;
  cv::Mat corners(2, 2, CV_8UC3);
  for (int i = 0; i < 4; ++i) {
    const cv::Scalar c = randomColour(rng, rng.uniformInt(0, 2));
    corners.at<cv::Vec3b>(i / 2, i % 2) =
        cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                  cv::saturate_cast<uchar>(c[2]));
  }
  cv::resize(corners, roi, roi.size(), 0, 0, cv::INTER_LINEAR);
  const int n = rng.uniformInt(2, 7);
  const int w = roi.cols, h = roi.rows;
  for (int i = 0; i < n; ++i) {
    const cv::Scalar c = randomColour(rng, rng.uniformInt(0, 2));
    const cv::Point ctr(rng.uniformInt(0, w - 1), rng.uniformInt(0, h - 1));
    const int type = rng.uniformInt(0, 3);
    if (type == 0) {
      const cv::Size ax(std::max(2, static_cast<int>(rng.uniform(0.05, 0.4) * w)),
                        std::max(2, static_cast<int>(rng.uniform(0.05, 0.4) * h)));
      cv::ellipse(roi, ctr, ax, rng.uniform(0, 180), 0, 360, c, cv::FILLED, cv::LINE_AA);
    } else if (type == 1) {
      const cv::RotatedRect rr(ctr,
                               cv::Size2f(rng.uniform(0.1, 0.7) * w, rng.uniform(0.05, 0.4) * h),
                               static_cast<float>(rng.uniform(0, 180)));
      cv::Point2f p[4];
      rr.points(p);
      std::vector<cv::Point> poly(p, p + 4);
      cv::fillConvexPoly(roi, poly, c, cv::LINE_AA);
    } else if (type == 2) {
      // Soft blob: a blurred disc blended in.
      cv::Mat m(roi.size(), CV_32F, cv::Scalar(0));
      const int r = std::max(2, static_cast<int>(rng.uniform(0.05, 0.3) * std::min(w, h)));
      cv::circle(m, ctr, r, cv::Scalar(1), cv::FILLED);
      cv::GaussianBlur(m, m, cv::Size(0, 0), 0.4 * r);
      for (int y = 0; y < h; ++y) {
        auto* p = roi.ptr<cv::Vec3b>(y);
        const float* a = m.ptr<float>(y);
        for (int x = 0; x < w; ++x)
          for (int k = 0; k < 3; ++k)
            p[x][k] = cv::saturate_cast<uchar>(p[x][k] * (1 - a[x]) + c[k] * a[x]);
      }
    } else {
      const int y0 = rng.uniformInt(0, h - 1),
                t = std::max(1, static_cast<int>(rng.uniform(0.02, 0.15) * h));
      cv::rectangle(roi, cv::Rect(0, y0, w, t), c, cv::FILLED);
    }
  }
}

}  // namespace

BookLook bookLook(uint64_t texture_seed) {
  Rng rng(mixSeed(texture_seed, 0xB00C));
  BookLook L;
  L.seed = texture_seed;
  const int kind = rng.uniformInt(0, 2);
  L.base = randomColour(rng, kind);
  L.band = randomColour(rng, (kind + rng.uniformInt(1, 2)) % 3);
  L.has_band = rng.chance(0.35);
  L.band_frac = rng.uniform(0.08, 0.2);
  const double lb = luma(L.base);
  if (lb < 120) {
    // Light lettering on dark covers: white, cream or gold.
    const int t = rng.uniformInt(0, 2);
    L.text = t == 0   ? cv::Scalar(240, 240, 240)
             : t == 1 ? cv::Scalar(200, 235, 245)
                      : cv::Scalar(60, 170, 215);
  } else {
    L.text = rng.chance(0.6) ? cv::Scalar(25, 25, 25) : randomColour(rng, 0);
  }
  L.accent = randomColour(rng, rng.uniformInt(0, 2));
  const double tint = rng.uniform(0, 25);  // old pages are yellowish
  const double v = rng.uniform(225, 245);
  L.page = cv::Scalar(v - tint, v - 0.3 * tint, v);
  L.hardcover = rng.chance(0.55);
  L.board_m = L.hardcover ? rng.uniform(0.002, 0.003) : 0.0004;
  L.flip = rng.chance(0.5);
  L.font = kFonts[rng.uniformInt(0, 4)];
  L.layout = rng.uniformInt(0, 2);
  return L;
}

cv::Mat bookCover(const BookLook& look, const std::string& title, cv::Size texels, double texel_m) {
  const int W = std::max(texels.width, 2), H = std::max(texels.height, 2);
  const double mm = 0.001 / texel_m;
  cv::Mat img(H, W, CV_8UC3, look.base);
  Rng rng(mixSeed(look.seed, 0xC0FE));
  int x0 = 0;
  if (look.has_band) {
    x0 = static_cast<int>(std::lround(look.band_frac * W));
    cv::rectangle(img, cv::Rect(0, 0, x0, H), look.band, cv::FILLED);
    if (rng.chance(0.6))
      cv::rectangle(img, cv::Rect(x0, 0, std::max(1, static_cast<int>(0.8 * mm)), H), look.text,
                    cv::FILLED);
  }
  const int margin = static_cast<int>(rng.uniform(6, 14) * mm);
  const cv::Rect area(x0 + margin, margin, std::max(4, W - x0 - 2 * margin),
                      std::max(4, H - 2 * margin));
  const bool two = title.find(' ') != std::string::npos && rng.chance(0.6);
  const auto lines = splitTitle(title, two);
  const int tb_h = static_cast<int>(H * (two ? 0.2 : 0.12));
  if (look.layout == 0) {
    const int y0 = static_cast<int>(H * rng.uniform(0.3, 0.4)),
              y1 = static_cast<int>(H * rng.uniform(0.7, 0.8));
    const int inset = static_cast<int>(area.width * rng.uniform(0.0, 0.15));
    drawPicture(img(cv::Rect(area.x + inset, y0, area.width - 2 * inset, y1 - y0)), rng);
    putTextFit(img, lines, cv::Rect(area.x, static_cast<int>(0.06 * H), area.width, tb_h),
               look.text, look.font);
  } else if (look.layout == 1) {
    drawPicture(img(cv::Rect(x0, 0, W - x0, H)), rng);
    const cv::Rect block(area.x, area.y + static_cast<int>(0.03 * H), area.width,
                         tb_h + static_cast<int>(0.06 * H));
    cv::rectangle(img, block, look.base, cv::FILLED);
    putTextFit(img, lines,
               cv::Rect(block.x + block.width / 12, block.y + block.height / 8, block.width * 5 / 6,
                        block.height * 3 / 4),
               look.text, look.font);
  } else {
    const cv::Rect plate(area.x + area.width / 10, static_cast<int>(H * rng.uniform(0.18, 0.3)),
                         area.width * 8 / 10, tb_h + static_cast<int>(0.05 * H));
    cv::rectangle(img, plate, look.accent, cv::FILLED);
    cv::rectangle(img, plate, look.text, std::max(1, static_cast<int>(0.6 * mm)));
    const cv::Scalar plate_text =
        luma(look.accent) < 120 ? cv::Scalar(235, 235, 235) : cv::Scalar(20, 20, 20);
    putTextFit(img, lines,
               cv::Rect(plate.x + plate.width / 12, plate.y + plate.height / 8, plate.width * 5 / 6,
                        plate.height * 3 / 4),
               plate_text, look.font);
    const cv::Point ctr(area.x + area.width / 2, static_cast<int>(H * 0.62));
    cv::ellipse(img, ctr, cv::Size(area.width / 6, area.width / 6), 0, 0, 360, look.text,
                std::max(1, static_cast<int>(0.7 * mm)), cv::LINE_AA);
  }
  // Inner frames inset from the border: strong straight edges that are not the book border.
  if (look.layout == 2 || rng.chance(0.45)) {
    const int inset = static_cast<int>(rng.uniform(4, 10) * mm);
    const int th = std::max(1, static_cast<int>(rng.uniform(0.5, 1.5) * mm));
    cv::rectangle(img, cv::Rect(x0 + inset, inset, W - x0 - 2 * inset, H - 2 * inset), look.text,
                  th);
    if (rng.chance(0.35)) {
      const int in2 = inset + static_cast<int>(rng.uniform(2, 3.5) * mm);
      cv::rectangle(img, cv::Rect(x0 + in2, in2, W - x0 - 2 * in2, H - 2 * in2), look.text,
                    std::max(1, th / 2));
    }
  }
  // A block near the bottom (publisher band or series box).
  if (rng.chance(0.4)) {
    const int bh = static_cast<int>(rng.uniform(0.04, 0.09) * H);
    const cv::Rect blk(area.x, H - margin - bh - static_cast<int>(0.1 * H), area.width, bh);
    cv::rectangle(img, blk, look.accent, cv::FILLED);
  }
  putTextFit(img, {authorLine(rng)},
             cv::Rect(area.x + area.width / 6, static_cast<int>(0.87 * H), area.width * 2 / 3,
                      static_cast<int>(0.06 * H)),
             look.layout == 1 ? look.base : look.text, look.font, 1.0);
  // A slight prefilter: one-texel lines would otherwise alias into dashes when sampled at
  // about one texel per supersampled pixel. The book's outline is the face polygon, not the
  // texture, so it stays sharp.
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.6);
  cv::Mat lin = toLinear(img);
  addGrain(lin, mixSeed(look.seed, 0x6A), 0.025, 0.04);
  return lin;
}

cv::Mat bookSpine(const BookLook& look, const std::string& title, cv::Size texels,
                  double row_aspect) {
  const int W = std::max(texels.width, 2), H = std::max(texels.height, 2);
  const int hs = std::max(4, static_cast<int>(std::lround(H * row_aspect)));
  const cv::Scalar colour = look.has_band ? look.band : look.base;
  cv::Mat img(hs, W, CV_8UC3, colour);
  Rng rng(mixSeed(look.seed, 0x5B1E));
  const cv::Scalar text = luma(colour) < 120 ? cv::Scalar(225, 235, 240) : cv::Scalar(25, 25, 25);
  putTextFit(img, {title}, cv::Rect(W / 8, hs / 5, W * 5 / 8, hs * 3 / 5), text, look.font, 1.2);
  if (rng.chance(0.6)) {
    const int th = std::max(1, W / 300);
    for (int x : {W / 25, W - W / 25}) cv::rectangle(img, cv::Rect(x, 0, th, hs), text, cv::FILLED);
  }
  if (rng.chance(0.5))
    cv::circle(img, cv::Point(W * 27 / 32, hs / 2), std::max(1, hs / 5), text, cv::FILLED,
               cv::LINE_AA);
  cv::Mat full;
  cv::resize(img, full, cv::Size(W, H), 0, 0, cv::INTER_LINEAR);
  cv::Mat lin = toLinear(full);
  addGrain(lin, mixSeed(look.seed, 0x5B), 0.03, 0.04);
  return lin;
}

cv::Mat bookPages(const BookLook& look, cv::Size texels, double texel_v_m, uint64_t salt) {
  const int W = std::max(texels.width, 2), H = std::max(texels.height, 2);
  Rng rng(mixSeed(look.seed, 0x9A6E + salt));
  cv::Mat px(1, 1, CV_8UC3, look.page), cov(1, 1, CV_8UC3, look.base);
  const cv::Vec3f page = toLinear(px).at<cv::Vec3f>(0, 0);
  const cv::Vec3f cover = toLinear(cov).at<cv::Vec3f>(0, 0);
  const int board = std::max(1, static_cast<int>(std::lround(look.board_m / texel_v_m)));
  // Per-row brightness: stripes parallel to the cover (sheets and signatures).
  std::vector<float> row(H);
  for (int y = 0; y < H; ++y) {
    double f = 1.0 + 0.06 * rng.normal();
    if (rng.chance(0.04)) f *= 0.8;  // a gap between signatures
    row[y] = static_cast<float>(std::max(0.5, f));
  }
  std::vector<float> smooth(H);
  for (int y = 0; y < H; ++y)
    smooth[y] =
        0.25f * row[std::max(0, y - 1)] + 0.5f * row[y] + 0.25f * row[std::min(H - 1, y + 1)];
  const cv::Mat along =
      smoothNoise(cv::Size(W, 1), cv::Size(std::max(2, W / 40), 1), mixSeed(look.seed, salt + 77));
  cv::Mat out(H, W, CV_32FC3);
  for (int y = 0; y < H; ++y) {
    cv::Vec3f base;
    const bool is_board = y < board || y >= H - board;
    const bool gap = look.hardcover && (y == board || y == H - board - 1);
    if (is_board)
      base = cover * 0.85f;  // the board edge: cover cloth, a little darker
    else if (gap)
      base = page * 0.35f;  // shadowed gap between board and page block
    else
      base = page * smooth[y];
    auto* p = out.ptr<cv::Vec3f>(y);
    const float* a = along.ptr<float>(0);
    for (int x = 0; x < W; ++x) p[x] = base * (1.0f + 0.03f * a[x]);
  }
  return out;
}

}  // namespace rovis::sim::detail
