#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include "camera/chessboard_calibration.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "cli/image_io.h"
#include "common/error.h"
#include "common/image_pairs.h"

namespace rovis::cli {

namespace {
const char* kHelp =
    "usage: rovis-cli calibrate --dir DIR --out CALIB.yml [options]\n"
    "Calibrates the stereo rig from chessboard pairs (png, jpg, bmp, tif): DIR/<left-prefix>NAME\n"
    "and DIR/<right-prefix>NAME with the same NAME are one pair; or, when DIR has no such files,\n"
    "DIR/<left-prefix>/NAME and DIR/<right-prefix>/NAME (folders such as left/ and right/), or\n"
    "DIR/NAME<left-prefix>.EXT and DIR/NAME<right-prefix>.EXT (01_left.png, 01_right.png). Writes P_L,\n"
    "P_R, image_width, image_height, K_L, D_L, K_R, D_R (the format detect --calib reads) and\n"
    "prints the reprojection and epipolar errors and the baseline.\n"
    "  --board WxH         inner corners of the chessboard (default 9x6; without --board,\n"
    "                      images of another board are calibrated with the board they hold)\n"
    "  --square M          side of a square in metres, at most 0.5 (default 0.025)\n"
    "  --left-prefix P     (default left)\n"
    "  --right-prefix P    (default right)\n"
    "  --fix-aspect        fx = fy\n"
    "  --rational          OpenCV's rational distortion model (8 coefficients; wide-angle lenses)\n"
    "  --keep-all-pairs    do not leave out pairs whose stereo error is more than 3 times the\n"
    "                      median and 1 px (the board moved between the two exposures)\n"
    "  --world-from-left F the left camera's pose in the robot base (4x4 rigid transform under\n"
    "                      key world_from_left in a YAML/XML file, from a hand-eye\n"
    "                      calibration); without it the world is the left camera's frame\n"
    "An existing CALIB.yml is replaced only by a complete new one.\n";

}  // namespace

int runCalibrate(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << kHelp;
    return 0;
  }
  namespace fs = std::filesystem;
  const Args a(argv, {"dir", "out", "board", "square", "left-prefix", "right-prefix", "world-from-left"},
               {"fix-aspect", "rational", "keep-all-pairs"});
  camera::ChessboardOptions o;
  o.inner_corners = a.size("board", o.inner_corners, 2, 100);
  o.square_m = a.number("square", o.square_m, 1e-4, 0.5);  // metres: 25, for 25 mm, is refused
  o.fix_aspect_ratio = a.has("fix-aspect");
  o.rational_model = a.has("rational");
  o.drop_outlier_pairs = !a.has("keep-all-pairs");
  o.find_board_size = !a.has("board");
  o.check();
  const std::string dir = a.str("dir"), out = a.str("out");
  const std::string lp = a.str("left-prefix", "left"), rp = a.str("right-prefix", "right");
  std::optional<cv::Matx44d> world_from_left;
  if (a.has("world-from-left")) world_from_left = camera::loadRigidTransform(a.str("world-from-left"), "world_from_left");
  const ImagePairListing listing = listImagePairs(dir, lp, rp);
  if (listing.layout == ImagePairListing::Layout::kTwoFolders)
    std::printf("pairs from the folders %s/ and %s/\n", lp.c_str(), rp.c_str());
  else if (listing.layout == ImagePairListing::Layout::kSuffixes)
    std::printf("pairs from file names ending with %s and %s\n", lp.c_str(), rp.c_str());
  for (const auto& u : listing.unmatched) std::printf("%s: no partner, not used\n", u.c_str());
  std::vector<camera::ChessboardPair> pairs;
  for (const auto& p : listing.pairs) pairs.push_back({p.name, loadImage(p.left, "left"), loadImage(p.right, "right")});
  if (pairs.empty())
    throw Error(ErrorCode::kFileNotFound, "no image pairs " + lp + "NAME / " + rp + "NAME, " + lp + "/NAME / " + rp +
                                              "/NAME or NAME" + lp + " / NAME" + rp + " in " + dir);

  const camera::ChessboardCalibration c = camera::calibrateChessboard(pairs, o, world_from_left);
  if (c.board_size_found)
    std::printf("no %dx%d board in the images; they hold one of %dx%d inner corners, calibrated with that "
                "(--board to insist)\n",
                o.inner_corners.width, o.inner_corners.height, c.inner_corners.width, c.inner_corners.height);
  for (const auto& s : c.skipped) std::printf("pair %s: board not found in both images, not used\n", s.c_str());
  for (const auto& s : c.reordered)
    std::printf("pair %s: the right image's corners came from the board's other end, turned to match\n", s.c_str());
  for (const auto& d : c.dropped)
    std::printf("pair %s: stereo reprojection RMS %.3f px, far above the others: left out (--keep-all-pairs "
                "keeps it)\n",
                d.name.c_str(), d.stereo_px);
  std::printf("%zu of %zu pairs used, %dx%d pixels\n", c.used.size(), pairs.size(), c.calib.image_size.width,
              c.calib.image_size.height);
  std::printf("reprojection RMS: left %.3f px, right %.3f px, stereo %.3f px\n", c.rms_left_px,
              c.rms_right_px, c.rms_stereo_px);
  std::printf("mean epipolar error %.3f px, baseline %.4f m\n", c.mean_epipolar_px, c.baseline_m);
  // Per pair, with the ones far above the rest marked: the pairs to look at or to leave out.
  std::vector<double> worst;
  for (const auto& e : c.per_pair) worst.push_back(std::max({e.left_px, e.right_px, e.stereo_px}));
  std::vector<double> sorted = worst;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  for (size_t i = 0; i < c.per_pair.size(); ++i)
    std::printf("pair %s: reprojection RMS left %.3f px, right %.3f px, stereo %.3f px%s\n", c.per_pair[i].name.c_str(),
                c.per_pair[i].left_px, c.per_pair[i].right_px, c.per_pair[i].stereo_px,
                worst[i] > 2 * median && worst[i] > 0.3 ? "  <- more than twice the median: check this pair" : "");
  const cv::Matx33d& KL = c.calib.lens_L->K;
  const cv::Matx33d& KR = c.calib.lens_R->K;
  std::printf("left:  fx %.2f fy %.2f cx %.2f cy %.2f\nright: fx %.2f fy %.2f cx %.2f cy %.2f\n", KL(0, 0),
              KL(1, 1), KL(0, 2), KL(1, 2), KR(0, 0), KR(1, 1), KR(0, 2), KR(1, 2));
  std::printf("world: %s\n", world_from_left ? "robot base (--world-from-left)" : "the left camera's frame");

  // Write next to the target, then rename: a failure never leaves a half-written file.
  const fs::path target(out);
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(folder))
    throw Error(ErrorCode::kFileNotFound, "cannot write " + out + ": folder " + folder.string() + " does not exist");
  const fs::path part = folder / (".partial-" + std::to_string(::getpid()) + "-" + target.filename().string());
  try {
    camera::saveCalibration(c.calib, part.string());
    std::error_code ec;
    fs::rename(part, target, ec);
    if (ec) throw Error(ErrorCode::kFileNotFound, "cannot write " + out + ": " + ec.message());
  } catch (const Error& e) {
    std::error_code ec;
    fs::remove(part, ec);
    throw Error(e.code(), "cannot write " + out);
  }
  std::printf("-> %s\n", out.c_str());
  return 0;
}

}  // namespace rovis::cli
