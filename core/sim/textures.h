#pragma once
// Procedural textures of the simulated desk. Every function is deterministic in its seed and
// returns CV_32FC3 linear BGR albedo; texel (0, 0) lies at the face's origin corner. Designs
// are drawn in 8-bit sRGB-like values (gamma 2.2) and converted, so colours read naturally.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace rovis::sim::detail {

cv::Mat toLinear(const cv::Mat& bgr8);  // CV_8UC3 -> CV_32FC3, v = (c / 255)^2.2

// Multiplicative paper/board grain: fine per-texel noise plus a smooth low-frequency variation.
void addGrain(cv::Mat& linear, uint64_t seed, double fine, double coarse);

// A smooth random field in [-1, 1]: random values on a `grid` (cols x rows) interpolated.
cv::Mat smoothNoise(cv::Size size, cv::Size grid, uint64_t seed);

struct BookLook {
  uint64_t seed = 0;
  cv::Scalar base, band, text, accent, page;  // 8-bit BGR
  bool has_band = false;                      // a spine band of another colour on the cover
  double band_frac = 0.15;                    //   its width relative to the cover width
  bool hardcover = true;
  double board_m = 0.0025;  // cover board thickness seen on the page sides
  bool flip = false;        // spine on the footprint's -y side instead of +y
  int font = 0;
  int layout = 0;  // 0 picture in the middle, 1 full picture with title block, 2 type only
};
BookLook bookLook(uint64_t texture_seed);

// Cover: cols run from the spine to the fore-edge, rows from the head to the tail.
cv::Mat bookCover(const BookLook& look, const std::string& title, cv::Size texels, double texel_m);
// Spine: cols along the spine, rows from the top (cover side) down; row_aspect = texel height
// / texel width (the lettering is drawn with square texels, then stretched).
cv::Mat bookSpine(const BookLook& look, const std::string& title, cv::Size texels,
                  double row_aspect);
// Page sides (head, tail, fore-edge): fine stripes parallel to the cover; cover boards at the
// top and bottom rows. texel_v_m: texel height in metres.
cv::Mat bookPages(const BookLook& look, cv::Size texels, double texel_v_m, uint64_t salt);

cv::Mat sheetTexture(uint64_t seed, cv::Size texels, double texel_m);
// Pen: cols along the pen from its tip (col 0) to its end, rows across.
cv::Mat penTexture(uint64_t seed, cv::Size texels, bool top_face);
// Mug body unwrapped: cols around the circumference, rows from the rim down.
cv::Mat mugWrapTexture(uint64_t seed, cv::Size texels);
cv::Scalar mugColour(uint64_t seed);
// Mug top seen from above, a square of side 2 r: rim ring and a dark interior or coffee.
cv::Mat mugTopTexture(uint64_t seed, int texels, double rim_frac);

cv::Mat plainTexture(const cv::Scalar& bgr8, cv::Size texels, uint64_t seed);

// Desk top: wood with the grain along the columns.
cv::Mat deskTopTexture(uint64_t seed, cv::Size texels, double texel_m);
// Desk front and sides: a band of edge wood at the top, a darker panel below.
cv::Mat deskSideTexture(uint64_t seed, cv::Size texels, int band_rows);
cv::Mat floorTexture(uint64_t seed, cv::Size texels, double texel_m);
cv::Mat wallTexture(uint64_t seed, cv::Size texels, int skirting_rows);
// Marker paper: white square of `texels` with the ArUco pattern (DICT_4X4_50) of side
// texels / 1.25 in its centre, pattern top-left at texel (0, 0)'s side.
cv::Mat markerTexture(int marker_id, int texels);

}  // namespace rovis::sim::detail
