#pragma once
// The 2D result of one view (rovis-cli detect --left: one photograph, no stereo): which of the
// classified outlines are books.

#include <vector>

#include "common/quad.h"
#include "features/book_candidates.h"
#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

// Whether the view shows a side face below `top`: one of `candidates` is `top` with one side
// moved outwards (book_selection.h, oneSideMovedOut) by min_px to max_px, the face's bottom edge
// on the desk with the top's lateral borders running on down to it. A book has a thickness;
// a sheet of paper, a printed frame inside a cover or the desk's own border have none.
bool hasSideFace(const Quad& top, const std::vector<features::Candidate>& candidates,
                 double min_px, double max_px);

// The books of one view from its positives: most edge evidence first; "top + side face"
// outlines are not books alone; with ChainOptions::view_needs_side_face only outlines with a
// side face (hasSideFace); an outline overlapping an accepted one by more than max_overlap of
// the smaller is the same object.
std::vector<Book2D> viewBooks(const ViewResult& v, const ChainOptions& o);

}  // namespace rovis::pipeline
