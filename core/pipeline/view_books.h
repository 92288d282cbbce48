#pragma once
// The 2D result of one view (rovis-cli detect --left: one photograph, no stereo): which of the
// classified outlines are books.

#include <vector>

#include "common/quad.h"
#include "pipeline/recognition_chain.h"
#include "roi/image_down.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::pipeline {

// Whether the view shows a side face beyond one of the sides of `top` (full-image pixels of
// the segmentation's image): an edge parallel to that side, min_px to max_px outwards and at
// most max_fraction of the top's extent across that side, where the gradient across the side
// has a ridge of its own (a local maximum along the normal, not the side's own blurred flank)
// of at least `contrast` times the side's median contrast, at `support` of the samples (every
// 2 px along the side's middle 70 %, within 1 px of the offset).
// A book has a thickness, and a camera that looks at a desk obliquely sees the bottom edge of a
// face below its top; a sheet of paper, a shadow or the desk's own border shows none.
// Only sides facing `down` (ViewSideFaceOptions::min_facing) are looked beyond.
bool hasSideFace(const Quad& top, const segmentation::Segmentation& seg,
                 const ViewSideFaceOptions& options, const roi::ImageDown& down = {});

// Reorders `order` (indices into P, most edge evidence first) so that an outline and the one
// with a side moved outwards, parallel, within `fraction` of its edge evidence (a band printed
// inside a cover and the cover's border beyond it) come larger first, as the stereo selection
// does with ChainOptions::nested_tie_fraction. Not for a side facing `down` (by default the
// bottom of the image; from the marker's homography in viewBooks): beyond a side turned
// towards the camera the outer line can be its side face's bottom edge (the stereo selection
// asks the box model there; one image cannot).
void nestedTiesLargerFirst(const std::vector<Book2D>& P, double fraction, std::vector<int>* order,
                           const roi::ImageDown& down = {});

// The books of one view from its positives: most edge evidence first, nested near-ties larger
// first (nestedTiesLargerFirst, ChainOptions::nested_tie_fraction); "top + side face"
// outlines are not books alone; an outline overlapping an accepted one by more than
// max_overlap of the smaller is the same object; with view_side_face.enabled only outlines with
// a side face (hasSideFace) are accepted, and one without does not suppress others.
// `image` is the size of the view's image ("down" from the ROI's desk homography, when it has
// one).
std::vector<Book2D> viewBooks(const ViewResult& v, const ChainOptions& o, const cv::Size& image);

}  // namespace rovis::pipeline
