#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/chain_args.h"
#include "cli/commands.h"
#include "cli/image_io.h"
#include "pipeline/overlay.h"
#include "pipeline/result_json.h"
#include "control/extremum_seeking.h"

namespace rovis::cli {

namespace {

std::string helpText() {
  return "usage: rovis-cli detect --calib CALIB --left L.png --right R.png [options]\n"
         "       rovis-cli detect --left L.png [options]      (2D recognition only)\n"
         "Finds the books on the desk, prints a table and optionally writes JSON.\n"
         "  --roi X,Y,W,H          explicit region of interest (default: from the desk marker;\n"
         "                         with --left alone and no marker in view, the whole image)\n"
         "  --json OUT.json        write the result as JSON\n"
         "  --overlay OUT.png      draw ROI, Hough lines and books on the left image\n"
         "  --overlay-candidates   also draw every candidate outline\n"
         "  --closed-loop          choose T_H and T_HG by maximising the segmentation quality y\n"
         "                         (extremum seeking on the left image; overrides --canny-high and\n"
         "                         --hough-threshold) and report them\n"
         "  --n-max N              N_max of the quality measure (default 100)\n" +
         chainUsage();
}

void printStereo(const pipeline::StereoResult& r) {
  std::printf("%-3s %9s %9s %9s %8s %8s %8s %6s\n", "id", "x [m]", "y [m]", "z [m]", "phi",
              "theta", "psi", "conf");
  bool any_under = false;
  for (const auto& b : r.books) {
    std::printf("%-3d %9.4f %9.4f %9.4f %8.2f %8.2f %8.2f %6.2f%s\n", b.id, b.frame.origin[0],
                b.frame.origin[1], b.frame.origin[2], b.frame.phi_deg, b.frame.theta_deg,
                b.frame.psi_deg, b.confidence, b.under_another ? "  *" : "");
    any_under = any_under || b.under_another;
  }
  if (any_under) std::printf("* lies under another book, which the arm must move first\n");
  std::printf("%zu book(s); lines %zu/%zu, candidates %zu/%zu (left/right)%s\n", r.books.size(),
              r.left.segmentation.lines.size(), r.right.segmentation.lines.size(),
              r.left.candidates.size(), r.right.candidates.size(),
              r.desk_plane ? "" : "; desk plane unknown (marker not seen in both views)");
  if (!r.dropped_parts_left.empty())
    std::printf("%zu outline(s) not reported: the surface runs on beyond a side (part of a cover; "
                "--no-height-map keeps them)\n",
                r.dropped_parts_left.size());
  if (r.stereo_desk)
    std::printf("desk marker not in both views: desk plane measured in the stereo pair (%d of %d "
                "points on it, %.1f mm RMS)\n",
                r.stereo_desk->plane_points, r.stereo_desk->matched_points, r.stereo_desk->rms_m * 1000);
}

void printView(const pipeline::ViewResult& v) {
  std::printf("%-3s %-60s %6s\n", "id", "corners_left [px]", "conf");
  int id = 0;
  for (const auto& b : v.books) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%.1f,%.1f) (%.1f,%.1f) (%.1f,%.1f) (%.1f,%.1f)",
                  b.corners[0].x, b.corners[0].y, b.corners[1].x, b.corners[1].y, b.corners[2].x,
                  b.corners[2].y, b.corners[3].x, b.corners[3].y);
    std::printf("%-3d %-60s %6.2f\n", id++, buf, b.decision.confidence);
  }
  std::printf("%zu book(s); %zu lines, %zu candidates\n", v.books.size(),
              v.segmentation.lines.size(), v.candidates.size());
}

void writeOverlay(const Args& a, const cv::Mat& image, const pipeline::ViewResult& v,
                  const std::vector<Quad>& books) {
  pipeline::OverlayLayers layers;
  layers.candidates = a.has("overlay-candidates");
  const cv::Mat img = pipeline::drawOverlay(image, v, layers, books);
  if (!cv::imwrite(a.str("overlay"), img))
    throw Error(ErrorCode::kFileNotFound, "cannot write " + a.str("overlay"));
}

}  // namespace

int runDetect(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << helpText();
    return 0;
  }
  std::set<std::string> keys = chainKeys();
  keys.insert({"calib", "left", "right", "roi", "json", "overlay", "n-max"});
  const Args a(argv, keys, chainFlags({"overlay-candidates", "closed-loop"}));
  pipeline::ChainOptions o = chainOptions(a);
  const std::optional<cv::Rect> roi = a.rect("roi");
  const cv::Mat left = loadImage(a.str("left"), "left");
  if (a.has("right") != a.has("calib"))
    throw Error(ErrorCode::kBadArgument,
                "--right and --calib go together (stereo), or give --left alone (2D only)");
  // One photograph to examine (2D only) seldom shows the desk marker: then the whole image is
  // the ROI. A stereo pair without the marker in both views has its desk measured in stereo
  // (unless --no-stereo-desk), or needs an explicit ROI.
  o.whole_image_without_marker = !a.has("right");
  std::optional<camera::StereoCalibration> calib;
  cv::Mat right;
  if (a.has("right")) {
    calib = camera::loadCalibration(a.str("calib"));
    right = loadImage(a.str("right"), "right");
  }
  autoJpegChroma(a, left, isJpegFile(a.str("left")) || (a.has("right") && isJpegFile(a.str("right"))), &o);
  if (a.has("n-max") && !a.has("closed-loop")) throw Error(ErrorCode::kBadArgument, "--n-max needs --closed-loop");
  if (a.has("closed-loop")) {
    control::QualityOptions qo;
    qo.n_max = a.integer("n-max", qo.n_max, 1, 100000);
    const auto t0 = std::chrono::steady_clock::now();
    // The controller works on the ROI the chain will use: for a stereo pair the one
    // recognizeStereo finds (the desk measured in stereo when the marker is not in both views).
    const pipeline::WorkingView w = calib ? pipeline::stereoWorkingView(left, right, *calib, roi, o)
                                          : pipeline::workingView(left, roi, o);
    const control::ControllerResult c = control::tuneThresholds(w.image, w.roi, o.boundary, std::nullopt, qo);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    o.boundary.canny_high = c.canny_high;
    o.boundary.hough_threshold = c.hough;
    std::printf("closed loop: T_H %d, T_HG %d, y %.5g after %d evaluations (%s, T_H searched from %d, %.0f ms)\n",
                c.canny_high, c.hough, c.y, c.evaluations,
                c.converged ? "converged" : "evaluation budget spent", c.th_floor, ms);
  }
  if (!a.has("right")) {
    const pipeline::ViewResult v = pipeline::recognizeView(left, roi, o);
    if (!roi && !v.marker) std::printf("desk marker not in view: the whole image is the region of interest\n");
    printView(v);
    if (a.has("json")) pipeline::writeJsonFile(pipeline::toJson(v, left.size(), o), a.str("json"));
    std::vector<Quad> quads;
    for (const auto& b : v.books) quads.push_back(b.corners);
    if (a.has("overlay")) writeOverlay(a, left, v, quads);
    return 0;
  }
  const pipeline::StereoResult r = pipeline::recognizeStereo(left, right, *calib, roi, o);
  printStereo(r);
  if (a.has("json")) pipeline::writeJsonFile(pipeline::toJson(r, left.size(), o), a.str("json"));
  std::vector<Quad> quads;
  for (const auto& b : r.books) quads.push_back(b.corners_left);
  if (a.has("overlay")) writeOverlay(a, left, r.left, quads);
  return 0;
}

}  // namespace rovis::cli
