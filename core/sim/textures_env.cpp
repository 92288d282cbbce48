// Textures of the desk, the room and the clutter, plus shared texture helpers.
#include <algorithm>
#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/internal.h"
#include "sim/textures.h"

namespace rovis::sim::detail {
namespace {

cv::Vec3f lin(const cv::Scalar& c) {
  auto f = [](double v) {
    return static_cast<float>(std::pow(std::clamp(v, 0.0, 255.0) / 255.0, 2.2));
  };
  return {f(c[0]), f(c[1]), f(c[2])};
}

cv::Scalar jitter(Rng& rng, cv::Scalar c, double amount) {
  const double k = 1.0 + amount * (2 * rng.uniform() - 1);
  for (int i = 0; i < 3; ++i)
    c[i] = std::clamp(c[i] * k * (1.0 + 0.3 * amount * (2 * rng.uniform() - 1)), 0.0, 255.0);
  return c;
}

std::string randomWord(Rng& rng, int n) {
  std::string w;
  for (int i = 0; i < n; ++i) w += static_cast<char>('a' + rng.uniformInt(0, 25));
  return w;
}

}  // namespace

cv::Mat toLinear(const cv::Mat& bgr8) {
  static const std::vector<float> lut = [] {
    std::vector<float> t(256);
    for (int i = 0; i < 256; ++i) t[i] = static_cast<float>(std::pow(i / 255.0, 2.2));
    return t;
  }();
  CV_Assert(bgr8.type() == CV_8UC3);
  cv::Mat out(bgr8.size(), CV_32FC3);
  for (int y = 0; y < bgr8.rows; ++y) {
    const uchar* s = bgr8.ptr<uchar>(y);
    float* d = out.ptr<float>(y);
    for (int x = 0; x < 3 * bgr8.cols; ++x) d[x] = lut[s[x]];
  }
  return out;
}

cv::Mat smoothNoise(cv::Size size, cv::Size grid, uint64_t seed) {
  grid.width = std::clamp(grid.width, 2, std::max(2, size.width));
  grid.height = std::clamp(grid.height, 2, std::max(2, size.height));
  cv::Mat g(grid, CV_32F);
  cv::RNG rng(seed | 1);  // cv::RNG (a fixed multiply-with-carry generator) for bulk fills
  rng.fill(g, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::Mat out;
  cv::resize(g, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

void addGrain(cv::Mat& linear, uint64_t seed, double fine, double coarse) {
  cv::Mat n(linear.size(), CV_32F);
  cv::RNG rng(seed | 1);
  rng.fill(n, cv::RNG::NORMAL, 0.0, fine);
  const cv::Mat c = smoothNoise(
      linear.size(), cv::Size(std::max(2, linear.cols / 60), std::max(2, linear.rows / 60)),
      mixSeed(seed, 1));
  for (int y = 0; y < linear.rows; ++y) {
    auto* p = linear.ptr<cv::Vec3f>(y);
    const float* a = n.ptr<float>(y);
    const float* b = c.ptr<float>(y);
    for (int x = 0; x < linear.cols; ++x)
      p[x] *= std::max(0.0f, 1.0f + a[x] + static_cast<float>(coarse) * b[x]);
  }
}

cv::Mat plainTexture(const cv::Scalar& bgr8, cv::Size texels, uint64_t seed) {
  cv::Mat out(cv::Size(std::max(2, texels.width), std::max(2, texels.height)), CV_32FC3,
              cv::Scalar(lin(bgr8)[0], lin(bgr8)[1], lin(bgr8)[2]));
  addGrain(out, seed, 0.02, 0.03);
  return out;
}

cv::Mat sheetTexture(uint64_t seed, cv::Size texels, double texel_m) {
  Rng rng(mixSeed(seed, 0x5EE7));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  const double mm = 0.001 / texel_m;
  const double v = rng.uniform(232, 250);
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(v - rng.uniform(0, 8), v - rng.uniform(0, 4), v));
  const int m = static_cast<int>(rng.uniform(16, 25) * mm);
  const double pitch = rng.uniform(4.0, 5.5) * mm;
  const double scale = 2.3 * mm / 21.0;  // Hershey simplex capitals are ~21 px at scale 1
  const cv::Scalar ink(rng.uniform(30, 70), rng.uniform(30, 70), rng.uniform(30, 70));
  cv::putText(img, randomWord(rng, 6) + " " + randomWord(rng, 8),
              cv::Point(m, m + static_cast<int>(5 * mm)), cv::FONT_HERSHEY_DUPLEX, 2.2 * scale, ink,
              std::max(1, static_cast<int>(0.4 * mm)), cv::LINE_AA);
  double y = m + 12 * mm;
  const bool figure = rng.chance(0.35);
  const int fig_y0 = static_cast<int>(H * rng.uniform(0.35, 0.55));
  const int fig_h = static_cast<int>(H * 0.22);
  while (y < H - m) {
    if (figure && y > fig_y0 && y < fig_y0 + fig_h + pitch) {
      const cv::Rect box(m + static_cast<int>(10 * mm), fig_y0,
                         W - 2 * m - static_cast<int>(20 * mm), fig_h);
      cv::rectangle(img, box, ink, std::max(1, static_cast<int>(0.3 * mm)));
      for (int k = 0; k < 6; ++k) {
        const int h = static_cast<int>(rng.uniform(0.1, 0.9) * box.height);
        const int bw = box.width / 8;
        cv::rectangle(img,
                      cv::Rect(box.x + bw / 2 + k * (bw + bw / 3), box.y + box.height - h, bw, h),
                      cv::Scalar(rng.uniform(80, 200), rng.uniform(80, 200), rng.uniform(80, 200)),
                      cv::FILLED);
      }
      y = fig_y0 + fig_h + 2 * pitch;
      continue;
    }
    if (rng.chance(0.12)) {  // paragraph break
      y += pitch;
      continue;
    }
    std::string line;
    const int max_chars = static_cast<int>((W - 2 * m) / (scale * 16.0));
    const int target =
        rng.chance(0.15) ? rng.uniformInt(max_chars / 4, max_chars * 3 / 4) : max_chars;
    while (static_cast<int>(line.size()) < target - 10)
      line += randomWord(rng, rng.uniformInt(2, 9)) + " ";
    cv::putText(img, line, cv::Point(m, static_cast<int>(y)), cv::FONT_HERSHEY_SIMPLEX, scale, ink,
                1, cv::LINE_AA);
    y += pitch;
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.6);  // against aliasing of hairline strokes
  cv::Mat out = toLinear(img);
  addGrain(out, mixSeed(seed, 3), 0.015, 0.02);
  return out;
}

cv::Mat penTexture(uint64_t seed, cv::Size texels, bool top_face) {
  Rng rng(mixSeed(seed, 0x9E9));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  static const cv::Scalar bodies[] = {{160, 60, 20},  {30, 30, 30},    {40, 40, 190},
                                      {60, 140, 40},  {230, 230, 230}, {170, 170, 165},
                                      {30, 160, 230}, {120, 40, 110}};
  const cv::Scalar body = jitter(rng, bodies[rng.uniformInt(0, 7)], 0.1);
  const cv::Scalar cap = rng.chance(0.5) ? body : cv::Scalar(30, 30, 30);
  cv::Mat img(H, W, CV_8UC3, body);
  const int tip = static_cast<int>(W * rng.uniform(0.05, 0.08));
  const int grip = static_cast<int>(W * rng.uniform(0.2, 0.32));
  const int cap0 = static_cast<int>(W * rng.uniform(0.6, 0.7));
  cv::rectangle(img, cv::Rect(0, 0, tip, H), cv::Scalar(150, 150, 150), cv::FILLED);
  cv::rectangle(img, cv::Rect(tip, 0, grip - tip, H), body * 0.5, cv::FILLED);
  cv::rectangle(img, cv::Rect(cap0, 0, W - cap0, H), cap, cv::FILLED);
  cv::rectangle(img, cv::Rect(cap0, 0, std::max(1, W / 150), H), cv::Scalar(200, 200, 200),
                cv::FILLED);
  if (top_face) {  // the clip
    const int cw = std::max(1, H / 4);
    cv::rectangle(img, cv::Rect(cap0 + W / 30, (H - cw) / 2, (W - cap0) * 2 / 3, cw),
                  cv::Scalar(190, 190, 195), cv::FILLED);
  }
  cv::Mat out = toLinear(img);
  addGrain(out, mixSeed(seed, 5), 0.015, 0.02);
  return out;
}

cv::Scalar mugColour(uint64_t seed) {
  Rng rng(mixSeed(seed, 0x3D6));
  static const cv::Scalar colours[] = {{235, 235, 235}, {40, 40, 180}, {150, 90, 30},
                                       {40, 180, 220},  {30, 30, 30},  {90, 150, 60},
                                       {200, 200, 190}};
  return jitter(rng, colours[rng.uniformInt(0, 6)], 0.06);
}

cv::Mat mugWrapTexture(uint64_t seed, cv::Size texels) {
  Rng rng(mixSeed(seed, 0x3D7));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  const cv::Scalar c = mugColour(seed);
  cv::Mat img(H, W, CV_8UC3, c);
  const bool dark = c[0] + c[1] + c[2] < 300;
  const cv::Scalar print = dark ? cv::Scalar(230, 230, 230) : cv::Scalar(40, 40, 40);
  if (rng.chance(0.4))
    cv::rectangle(img, cv::Rect(0, static_cast<int>(H * 0.3), W, static_cast<int>(H * 0.15)), print,
                  cv::FILLED);
  if (rng.chance(0.6)) {
    static const char* logos[] = {"LIBRARY", "COFFEE", "UNI", "I <3 BOOKS", "ROVIS"};
    const std::string logo = logos[rng.uniformInt(0, 4)];
    const int x0 = rng.uniformInt(0, W / 2);
    cv::putText(img, logo, cv::Point(x0, static_cast<int>(H * 0.62)), cv::FONT_HERSHEY_DUPLEX,
                W / 4.0 / (22.0 * logo.size() * 0.7), print, std::max(1, W / 250), cv::LINE_AA);
  }
  cv::Mat out = toLinear(img);
  addGrain(out, mixSeed(seed, 7), 0.01, 0.02);
  return out;
}

cv::Mat mugTopTexture(uint64_t seed, int texels, double rim_frac) {
  Rng rng(mixSeed(seed, 0x3D8));
  const int n = std::max(8, texels);
  const cv::Scalar c = mugColour(seed);
  cv::Mat img(n, n, CV_8UC3, c);
  const cv::Point ctr(n / 2, n / 2);
  const int r_in = static_cast<int>(0.5 * n * (1.0 - rim_frac));
  const bool coffee = rng.chance(0.6);
  if (coffee) {
    cv::circle(img, ctr, r_in, cv::Scalar(22, 35, 55), cv::FILLED, cv::LINE_AA);
    cv::circle(img, ctr, r_in - n / 40, cv::Scalar(15, 25, 42), cv::FILLED, cv::LINE_AA);
  } else {
    // Empty: the inner wall and bottom in shade, darker towards one side.
    cv::circle(img, ctr, r_in, c * 0.45, cv::FILLED, cv::LINE_AA);
    cv::circle(img, ctr + cv::Point(n / 20, n / 20), r_in * 3 / 4, c * 0.25, cv::FILLED,
               cv::LINE_AA);
  }
  cv::Mat out = toLinear(img);
  addGrain(out, mixSeed(seed, 9), 0.01, 0.02);
  return out;
}

cv::Mat deskTopTexture(uint64_t seed, cv::Size texels, double texel_m) {
  Rng rng(mixSeed(seed, 0xDE5C));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  // Light and dark wood; mean albedo about 0.25-0.4 depending on the variant.
  const double k = rng.uniform(0.85, 1.1);
  const cv::Vec3f light = lin(jitter(rng, cv::Scalar(125, 172, 208) * k, 0.05));
  const cv::Vec3f dark = lin(jitter(rng, cv::Scalar(70, 108, 150) * k, 0.05));
  const double period = rng.uniform(0.005, 0.011);
  const cv::Mat warp = smoothNoise({W, H},
                                   {std::max(2, static_cast<int>(W * texel_m / 0.12)),
                                    std::max(2, static_cast<int>(H * texel_m / 0.025))},
                                   mixSeed(seed, 1));
  const cv::Mat streak = smoothNoise({W, H},
                                     {std::max(2, static_cast<int>(W * texel_m / 0.05)),
                                      std::max(2, static_cast<int>(H * texel_m / 0.0012))},
                                     mixSeed(seed, 2));
  const cv::Mat low = smoothNoise({W, H}, {4, 3}, mixSeed(seed, 3));
  // Veneer strips along the grain, each with its own ring phase and tone.
  const int n_strips = rng.uniformInt(1, 4);
  std::vector<int> strip_of(H, 0);
  std::vector<double> phase(n_strips), tone(n_strips);
  std::vector<int> bounds;
  for (int s = 0; s < n_strips; ++s) {
    phase[s] = rng.uniform(0, 1) * period * 20;
    tone[s] = rng.uniform(0.9, 1.1);
    if (s) bounds.push_back(static_cast<int>(H * (s + rng.uniform(-0.25, 0.25)) / n_strips));
  }
  for (int y = 0, s = 0; y < H; ++y) {
    while (s < static_cast<int>(bounds.size()) && y >= bounds[s]) ++s;
    strip_of[y] = s;
  }
  cv::Mat out(H, W, CV_32FC3);
  for (int y = 0; y < H; ++y) {
    const int s = strip_of[y];
    const bool joint = std::find(bounds.begin(), bounds.end(), y) != bounds.end();
    const float* wp = warp.ptr<float>(y);
    const float* sp = streak.ptr<float>(y);
    const float* lp = low.ptr<float>(y);
    auto* p = out.ptr<cv::Vec3f>(y);
    for (int x = 0; x < W; ++x) {
      const double pos = (y * texel_m + 0.012 * wp[x] + phase[s]) / period;
      const double f = pos - std::floor(pos);
      const double c = 0.5 + 0.5 * std::cos(2 * kPi * f);
      const double ring = c * c * c * c * c * c;
      const double t = std::clamp(0.2 + 0.45 * ring + 0.22 * sp[x] + 0.12 * lp[x], 0.0, 1.0);
      cv::Vec3f v = light * static_cast<float>(1 - t) + dark * static_cast<float>(t);
      v *= static_cast<float>(tone[s] * (joint ? 0.75 : 1.0));
      p[x] = v;
    }
  }
  addGrain(out, mixSeed(seed, 4), 0.02, 0.0);
  return out;
}

cv::Mat deskSideTexture(uint64_t seed, cv::Size texels, int band_rows) {
  Rng rng(mixSeed(seed, 0xDE5D));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  cv::Mat img(H, W, CV_8UC3, jitter(rng, cv::Scalar(88, 92, 98), 0.1));
  cv::rectangle(img, cv::Rect(0, 0, W, std::min(H, band_rows)),
                jitter(rng, cv::Scalar(70, 100, 140), 0.1), cv::FILLED);
  cv::Mat out = toLinear(img);
  addGrain(out, mixSeed(seed, 6), 0.03, 0.05);
  return out;
}

cv::Mat floorTexture(uint64_t seed, cv::Size texels, double texel_m) {
  Rng rng(mixSeed(seed, 0xF100));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  const cv::Vec3f base = lin(jitter(rng, cv::Scalar(78, 70, 64), 0.15));
  const cv::Mat mottle =
      smoothNoise({W, H}, {std::max(2, W / 20), std::max(2, H / 20)}, mixSeed(seed, 1));
  cv::Mat speck(H, W, CV_32F);
  cv::RNG(mixSeed(seed, 2) | 1).fill(speck, cv::RNG::NORMAL, 0.0, 0.12);
  const int tile = std::max(2, static_cast<int>(0.5 / texel_m));
  cv::Mat out(H, W, CV_32FC3);
  for (int y = 0; y < H; ++y) {
    auto* p = out.ptr<cv::Vec3f>(y);
    for (int x = 0; x < W; ++x) {
      const bool seam = (x % tile) == 0 || (y % tile) == 0;
      const float f =
          (1.0f + 0.15f * mottle.at<float>(y, x) + speck.at<float>(y, x)) * (seam ? 0.6f : 1.0f);
      p[x] = base * std::max(0.2f, f);
    }
  }
  return out;
}

cv::Mat wallTexture(uint64_t seed, cv::Size texels, int skirting_rows) {
  Rng rng(mixSeed(seed, 0x3A11));
  const int W = std::max(2, texels.width), H = std::max(2, texels.height);
  cv::Mat img(H, W, CV_8UC3, jitter(rng, cv::Scalar(196, 206, 214), 0.06));
  const int y0 = std::max(0, H - skirting_rows);
  cv::rectangle(img, cv::Rect(0, y0, W, H - y0), cv::Scalar(58, 58, 62), cv::FILLED);
  cv::rectangle(img, cv::Rect(0, y0, W, std::max(1, skirting_rows / 10)), cv::Scalar(90, 90, 95),
                cv::FILLED);
  cv::Mat out = toLinear(img);
  addGrain(out, mixSeed(seed, 8), 0.015, 0.04);
  return out;
}

cv::Mat markerTexture(int marker_id, int texels) {
  const int inner = static_cast<int>(std::lround(texels / kMarkerPaperScale));
  const int off = (texels - inner) / 2;
  cv::Mat pattern;
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::aruco::drawMarker(dict, marker_id, inner, pattern, 1);
  // Toner black reflects ~4 %, the paper ~87 %.
  cv::Mat img(texels, texels, CV_8UC3, cv::Scalar(240, 241, 242));
  for (int y = 0; y < inner; ++y)
    for (int x = 0; x < inner; ++x)
      if (pattern.at<uchar>(y, x) < 128)
        img.at<cv::Vec3b>(y + off, x + off) = cv::Vec3b(59, 59, 59);
  return toLinear(img);
}

}  // namespace rovis::sim::detail
