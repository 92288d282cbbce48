#include "cli/chain_args.h"

#include <filesystem>

namespace rovis::cli {

const std::set<std::string>& chainKeys() {
  static const std::set<std::string> k = {"canny-high", "hough-threshold", "desk", "classifier", "working-width"};
  return k;
}

std::set<std::string> chainFlags(std::set<std::string> own) {
  own.insert("no-occlusion-search");
  own.insert("no-cover-plane");
  own.insert("no-side-fit");
  own.insert("no-left-lift");
  own.insert("no-level-repair");
  own.insert("no-implausible-repair");
  own.insert("no-stereo-desk");
  own.insert("no-desk-scale");
  own.insert("no-height-map");
  own.insert("no-side-face-test");
  own.insert("any-side-face");
  own.insert("correlate-marker");
  own.insert("marker-corners");
  own.insert("jpeg-chroma");
  own.insert("no-jpeg-chroma");
  return own;
}

std::string chainUsage() {
  return "  --canny-high T_H       Canny high threshold, [0, 255] (T_L = 0.4 T_H)\n"
         "  --hough-threshold T_HG Hough accumulator threshold, [0, 100]\n"
         "  --desk FILE            desk geometry relative to the marker (YAML/XML)\n"
         "  --classifier FILE      class means (YAML/XML), or 'paper' for the paper's Eq. 6;\n"
         "                         default: resources/book_classifier.yml if present\n"
         "                         (none is shipped), else the paper's Eq. 6\n"
         "  --working-width W      images of another width are resampled to W pixels for the\n"
         "                         chain, results mapped back (default 1024; 0 = never)\n"
         "  --no-occlusion-search  do not look again for books partly hidden under the books\n"
         "                         found (ChainOptions::find_occluded)\n"
         "  --no-cover-plane       depth from the corners alone, not refined over the cover\n"
         "                         (ChainOptions::cover_plane)\n"
         "  --no-side-fit          keep each chosen book's sides on their Hough lines instead of\n"
         "                         fitting them to the edges between its corners\n"
         "                         (ChainOptions::fit_sides)\n"
         "  --no-left-lift         do not lift a \"top + side face\" outline that only the left\n"
         "                         view has to its top (with the height its far half correlates\n"
         "                         at between the views; ChainOptions::lift_left_only)\n"
         "  --no-level-repair      keep the corners' depth of a top whose cover is too flat to\n"
         "                         correlate even where it tilts more than 3 degrees against the\n"
         "                         desk (ChainOptions::flat_cover_max_tilt_deg = 90)\n"
         "  --no-implausible-repair  drop a left outline whose best right partner triangulates\n"
         "                         into a top that cannot lie on the desk, instead of trying to\n"
         "                         repair one side moved by at most 8 px (ChainOptions::\n"
         "                         repair_implausible_max_shift_px = 0)\n"
         "  --jpeg-chroma          sharpen the images' chroma before the edges, as for images\n"
         "                         decoded from JPEG (BoundaryOptions::jpeg_chroma); detect does\n"
         "                         so for JPEG files of about the working width by itself (not\n"
         "                         with --closed-loop), demo with --jpeg-quality; --no-jpeg-chroma\n"
         "                         never\n"
         "  --no-height-map        keep chosen outlines whose surface runs on beyond a side (parts\n"
         "                         of a cover), and do not widen outlines over a band at their\n"
         "                         level (dense stereo, ChainOptions::height_map)\n"
         "  --no-side-face-test    the 2D recognition (--left alone) also reports outlines\n"
         "                         without a side face beyond them (flat objects; a desk seen\n"
         "                         straight from above with the marker in view, whose ROI\n"
         "                         leaves the desk's border out; ChainOptions::view_side_face)\n"
         "  --any-side-face        the 2D recognition looks for a side face beyond any side, not\n"
         "                         only beyond the sides turned towards the camera (\"down\" in\n"
         "                         the image from the marker's homography, else the bottom of\n"
         "                         the image): a view from above without the marker\n"
         "                         (ViewSideFaceOptions::min_facing = -1)\n"
         "  --correlate-marker     the desk plane from the marker's whole interior correlated\n"
         "                         between the views, not from its four corners, also where the\n"
         "                         marker is not over-exposed (ChainOptions::correlate_marker_plane)\n"
         "  --marker-corners       the desk plane from the marker's four corners even where it\n"
         "                         is over-exposed (ChainOptions::correlate_marker_clipped = 2)\n"
         "  --no-desk-scale        keep the working width whatever size the marker is seen at\n"
         "                         (ChainOptions::desk_px_per_m = 0)\n"
         "  --no-stereo-desk       without the marker in both views, fail (or, with --roi, run\n"
         "                         without a desk plane) instead of measuring the desk in the\n"
         "                         stereo pair (ChainOptions::stereo_desk)\n";
}

std::string defaultClassifierPath() {
  return std::string(ROVIS_RESOURCES_DIR) + "/book_classifier.yml";
}

void autoJpegChroma(const Args& a, const cv::Mat& image, bool decoded_from_jpeg, pipeline::ChainOptions* o) {
  // The closed loop and the quality surface work on the image as decoded (it finds the
  // thresholds for the soft colour borders itself; eval/closed_loop_method.cpp).
  if (!decoded_from_jpeg || a.has("no-jpeg-chroma") || a.has("closed-loop") || image.empty()) return;
  // Resampled to a working width well below its own, the image's chroma is sharp again.
  const int width = pipeline::chainWorkingWidth(image, *o);  // 0: the image's own
  o->boundary.jpeg_chroma = width == 0 || width >= 0.75 * image.cols;
}

pipeline::ChainOptions chainOptions(const Args& a) {
  pipeline::ChainOptions o;
  o.boundary.canny_high = a.number("canny-high", o.boundary.canny_high, 0, 255);
  o.boundary.hough_threshold = a.integer("hough-threshold", o.boundary.hough_threshold, 0, 100);
  o.working_width_px = a.integer("working-width", o.working_width_px, 0, 8192);
  o.find_occluded = !a.has("no-occlusion-search");
  o.cover_plane.enabled = !a.has("no-cover-plane");
  o.fit_sides = !a.has("no-side-fit");
  o.lift_left_only = !a.has("no-left-lift");
  if (a.has("no-level-repair")) o.flat_cover_max_tilt_deg = 90;
  if (a.has("no-implausible-repair")) o.repair_implausible_max_shift_px = 0;
  o.stereo_desk.enabled = !a.has("no-stereo-desk");
  o.height_map.enabled = !a.has("no-height-map");
  o.boundary.jpeg_chroma = a.has("jpeg-chroma") && !a.has("no-jpeg-chroma");
  o.view_side_face.enabled = !a.has("no-side-face-test");
  if (a.has("any-side-face")) o.view_side_face.min_facing = -1;
  o.correlate_marker_plane = a.has("correlate-marker");
  if (a.has("marker-corners")) o.correlate_marker_clipped = 2;
  if (a.has("no-desk-scale")) o.desk_px_per_m = 0;
  if (a.has("desk")) o.desk = roi::loadDeskGeometry(a.str("desk"));
  const std::string cls = a.str("classifier", "");
  if (cls == "paper") {
    o.classifier = classify::ClassifierOptions{};
  } else if (!cls.empty()) {
    o.classifier = classify::loadClassifier(cls);
  } else if (std::filesystem::exists(defaultClassifierPath())) {
    o.classifier = classify::loadClassifier(defaultClassifierPath());
  }
  o.check();
  return o;
}

}  // namespace rovis::cli
