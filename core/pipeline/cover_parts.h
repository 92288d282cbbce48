#pragma once
// What the dense heights of the pair (stereo/height_map.h, pipeline/level_surfaces.h) do to the
// books the stereo selection chose. Lines and corners cannot tell a cover's print from its
// border; the surface around an outline can.
#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "pipeline/book_selection.h"
#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

// Of the chosen matches `kept` (res: the pair's result so far, its desk plane if known), an
// outline whose surface runs on beyond one of its sides is widened to the outline out to the
// border among `all` matches or the left view's outlines where the band between lies at its
// level, else dropped and listed in res->dropped_parts_left. Without a desk plane each outline
// is judged against its own top instead (flat prints). With the desk plane, an outline whose
// interior lies below its top over more than ChainOptions::max_interior_below (interiorBelow:
// the desk or a lower book seen through it) is dropped too. Nothing happens with
// ChainOptions::height_map off or max_surface_beyond = 1, or where the pair cannot be matched.
// With `heights`, the dense heights used (with the desk plane) are handed out there; with
// `seen_through`, the left outlines dropped because the desk or a lower book shows inside them.
// With `reuse`, dense heights of an earlier call on the same pair: used again when their region
// covers this call's (semi-global matching over another region gives other heights near its
// borders, and a band's level then moves across the gate from one selection round to the next),
// else the heights computed here are kept there.
struct CoverHeights {
  cv::Rect region;
  std::optional<stereo::HeightMap> map;
};
void dropCoverParts(std::vector<StereoMatch>* kept, StereoResult* res, const cv::Mat& grey_L,
                    const cv::Mat& grey_R, const camera::StereoCalibration& calib,
                    const ChainOptions& o, const std::vector<StereoMatch>& all,
                    std::optional<stereo::HeightMap>* heights = nullptr,
                    std::vector<Quad>* seen_through = nullptr, CoverHeights* reuse = nullptr);

// Two outlines of one view whose opposite sides lie on the same two lines (within 2.5 px and 3
// degrees) and that touch along them (the union at most 10 px longer than both together): the
// outline that joins them. Every way the sides pair up gives one (usually the same outline).
struct PartsUnion {
  using Corner = std::pair<int, int>;  // (0: the first outline, 1: the second; its corner)
  Quad corners;                        // top-left first, clockwise
  std::array<Corner, 4> from{};        // where corner k comes from
};
std::vector<PartsUnion> adjoiningUnions(const Quad& a, const Quad& b);

// Parts of one cover (cut by a printed band or the spine) come out as separate coplanar
// rectangles sharing two collinear opposite sides and touching. Joins them into one book while
// the union passes the stereo checks; returns the merged list of kept matches.
std::vector<StereoMatch> mergeCoverParts(std::vector<StereoMatch> kept, const ViewResult& left,
                                         const cv::Mat& grey_L, const cv::Mat& grey_R,
                                         const camera::StereoCalibration& calib,
                                         const ChainOptions& o);

}  // namespace rovis::pipeline
