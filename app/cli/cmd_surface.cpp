#include <chrono>
#include <cstdio>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "cli/chain_args.h"
#include "cli/commands.h"
#include "cli/image_io.h"
#include "control/extremum_seeking.h"
#include "control/quality_surface.h"

namespace rovis::cli {

namespace {

std::string helpText() {
  return "usage: rovis-cli surface --left L.png [--calib CALIB] [--roi X,Y,W,H] --csv OUT.csv --png OUT.png\n"
         "The segmentation quality y(T_H, T_HG) (paper Eq. 10, Fig. 10) over the desk ROI of one image.\n"
         "  --calib CALIB          checks the image size against the calibration\n"
         "  --roi X,Y,W,H          explicit region of interest (default: from the desk marker)\n"
         "  --csv OUT.csv          one row per grid point: canny_high,hough_threshold,y,lines\n"
         "  --png OUT.png          heat map with colour bar, the grid maximum and the controller's path\n"
         "  --step N               grid step in both thresholds (default 1)\n"
         "  --n-max N              N_max of Eq. 10 (default 100)\n"
         "  --naive                compute it the slow way (cv::Canny + cv::HoughLines per point)\n" +
         chainUsage();
}

}  // namespace

int runSurface(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << helpText();
    return 0;
  }
  std::set<std::string> keys = chainKeys();
  keys.insert({"calib", "left", "roi", "csv", "png", "step", "n-max"});
  const Args a(argv, keys, chainFlags({"naive"}));
  if (!a.has("csv") && !a.has("png"))
    throw Error(ErrorCode::kBadArgument, "give --csv OUT.csv and/or --png OUT.png");
  const pipeline::ChainOptions o = chainOptions(a);
  control::QualityOptions qo;
  qo.n_max = a.integer("n-max", qo.n_max, 1, 100000);
  control::SurfaceGrid grid;
  grid.th_step = grid.thg_step = a.integer("step", 1, 1, 100);
  const cv::Mat left = loadImage(a.str("left"), "left");
  if (a.has("calib")) {
    const camera::StereoCalibration calib = camera::loadCalibration(a.str("calib"));
    if (calib.image_size != left.size())
      throw Error(ErrorCode::kBadImage, "left image is " + std::to_string(left.cols) + "x" +
                                            std::to_string(left.rows) + " but the calibration is for " +
                                            std::to_string(calib.image_size.width) + "x" +
                                            std::to_string(calib.image_size.height));
  }
  // At the chain's working resolution, like the thresholds the chain applies.
  const pipeline::WorkingView w = pipeline::workingView(left, a.rect("roi"), o);
  const control::SurfaceInput in = control::surfaceInput(w.image, w.roi, o.boundary);
  const auto t0 = std::chrono::steady_clock::now();
  const control::QualitySurface s = a.has("naive") ? control::naiveSurface(in, grid, qo) : control::fastSurface(in, grid, qo);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  cv::Point at;
  const double ymax = s.maximum(&at);
  control::QualityProbe probe(in, qo);
  const control::ControllerResult c = control::seekThresholds(probe, std::nullopt);
  std::printf("surface %dx%d points in %.0f ms; grid maximum y = %.6g at T_H %d, T_HG %d (%d lines)\n",
              s.y.cols, s.y.rows, ms, ymax, grid.th(at.x), grid.thg(at.y), s.lines.at<int>(at.y, at.x));
  std::printf("controller (cold start): y = %.6g at T_H %d, T_HG %d after %d evaluations\n", c.y,
              c.canny_high, c.hough, c.evaluations);
  if (a.has("csv")) control::writeSurfaceCsv(s, a.str("csv"));
  if (a.has("png")) {
    const cv::Mat img = control::renderSurface(s, c.path, grid.th_step == 1 ? 3 : 3 * grid.th_step);
    if (!cv::imwrite(a.str("png"), img)) throw Error(ErrorCode::kFileNotFound, "cannot write " + a.str("png"));
  }
  return 0;
}

}  // namespace rovis::cli
