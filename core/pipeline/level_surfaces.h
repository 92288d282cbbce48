#pragma once
// What the dense heights of the desk's surfaces (stereo/height_map.h) say about a top outline:
// its own level, whether that surface runs on beyond its sides (a cover part, not a book), and
// whether a band beside it lies at that level (part of the same top). Used by the chain once
// the books are chosen (cover_parts.cpp, dropCoverParts and widenToLevelBands).
#include <optional>

#include "common/quad.h"
#include "stereo/height_map.h"

namespace rovis::pipeline {

// Whether the surface of a top outline (left pixels as delivered) runs on beyond its sides: of
// its four sides the largest fraction of the surface beyond it (from 4 px out to a quarter of
// the outline's extent across that side, over the side's middle 70 %) that lies within tol_m of
// the outline's own surface (the median height of its interior, inset by 15 %). A book's top
// ends at its borders (the desk, a side face or a lower book lies beyond them); a cover part,
// a printed frame or a title block is surrounded by more of the same cover. 0 when the map has
// too few heights inside the outline or beyond every side to tell.
// start_px: where the strips begin (4 px; further where the matching window reaches across
// the border from further out).
double surfaceBeyond(const stereo::HeightMap& map, const Quad& left_px, double tol_m, double start_px = 4.0);

// The median height of an outline's interior (the middle 70 % of it, on a 15 x 15 grid);
// nullopt when fewer than 20 of those pixels have a height.
std::optional<double> interiorHeight(const stereo::HeightMap& map, const Quad& left_px);

// Fraction of an outline's interior (the grid of interiorHeight) lower than `top` by more than
// max(drop_fraction * top, min_drop_m): the desk or a lower book seen through where a top would
// be. A book's top hides everything below it inside its outline; an outline strung across two
// books has the desk between them inside. The 9 mm keep a thin book's top clear of the dense
// heights' noise (a 6 mm floor dropped two 12-13 mm books of seeds 101-200). NaN when fewer than
// 20 of the pixels have a height.
double interiorBelow(const stereo::HeightMap& map, const Quad& left_px, double top,
                     double drop_fraction = 0.5, double min_drop_m = 0.009);

// The band between side `side` of `inner` and the parallel side of `outer` (oneSideMovedOut, book_selection.h):
// its mean width in pixels, and the fraction of it (15 x 3 samples over its middle, along 70 %
// of its length and at 30, 50 and 70 % across) within tol_m of the height `top`; NaN when fewer
// than 10 samples have a height.
struct LevelBand {
  double width_px = 0;
  double level = 0;
};
LevelBand bandAtLevel(const stereo::HeightMap& map, const Quad& inner, const Quad& outer, int side,
                      double top, double tol_m);

}  // namespace rovis::pipeline
