#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "camera/stereo_calibration.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::cli {

namespace {
const char* kHelp =
    "usage: rovis-cli simulate --seed N --lux L --out DIR [options]\n"
    "Renders the simulated library desk with its stereo rig and writes DIR/left.png,\n"
    "DIR/right.png, DIR/calib.yml (P_L, P_R), DIR/desk.yml and DIR/truth.json.\n"
    "  --seed N        scene and noise seed (default 1)\n"
    "  --lux L         mean illuminance on the desk, [1, 100000] (default 500)\n"
    "  --daylight F    share of window daylight, [0, 1] (default 0: artificial light)\n"
    "  --min-books N, --max-books N   number of books, [1, 5] (default 1..5)\n"
    "  --pan DEG, --tilt DEG          pan-tilt head angles (default 0, -50; -90 looks straight down)\n"
    "  --head-x X      the head's distance ahead of the robot base in m (default 0; 0.7 is over\n"
    "                  the desk's middle, for a view from above)\n"
    "  --k1 K          radial lens distortion of both cameras (default 0: none, no K/D written)\n"
    "  --image-size WxH  sensor size in pixels, same field of view (default 1024x768)\n"
    "  --plain-desk    a plain grey desk top without grain\n"
    "  --baseline B    the distance of the two cameras in m (default 0.12)\n"
    "  --no-marker     a desk without its marker (detect then measures the desk in stereo;\n"
    "                  truth.json still gives where the marker would be)\n";
}

int runSimulate(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << kHelp;
    return 0;
  }
  const Args a(argv, {"seed", "lux", "out", "daylight", "min-books", "max-books", "pan", "tilt", "head-x", "baseline", "k1", "image-size"},
               {"no-marker", "plain-desk"});
  const int seed = a.integer("seed", 1, 0, 2000000000);
  sim::Illumination light;
  light.lux = a.number("lux", 500, 1, 100000);
  light.daylight_fraction = a.number("daylight", 0, 0, 1);
  sim::SceneOptions so;
  so.min_books = a.integer("min-books", so.min_books, 1, 5);
  so.max_books = a.integer("max-books", so.max_books, 1, 5);
  if (so.min_books > so.max_books)
    throw Error(ErrorCode::kBadArgument, "--min-books must not exceed --max-books");
  sim::RigOptions rig = sim::RigOptions().withImageSize(
      a.size("image-size", sim::RigOptions().image_size, 16, 8192));
  rig.pan_deg = a.number("pan", rig.pan_deg, -170, 170);
  rig.tilt_deg = a.number("tilt", rig.tilt_deg, -90, 30);
  rig.head_position[0] = a.number("head-x", rig.head_position[0], -2, 2);
  rig.baseline_m = a.number("baseline", rig.baseline_m, 0.01, 2);
  rig.k1 = a.number("k1", 0, -1, 1);
  const std::string out = a.str("out");
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (!std::filesystem::is_directory(out))
    throw Error(ErrorCode::kFileNotFound, "cannot create output folder " + out);

  sim::Scene scene = sim::generateScene(static_cast<uint64_t>(seed), so);
  scene.desk.draw_marker = !a.has("no-marker");
  scene.desk.plain_top = a.has("plain-desk");
  const sim::StereoRender r = sim::renderStereo(scene, rig, light, {}, static_cast<uint64_t>(seed));
  for (const auto& [name, img] : {std::pair<std::string, cv::Mat>{"left.png", r.left}, {"right.png", r.right}})
    if (!cv::imwrite(out + "/" + name, img))
      throw Error(ErrorCode::kFileNotFound, "cannot write " + out + "/" + name);
  camera::saveCalibration(sim::rigCalibration(rig), out + "/calib.yml");
  roi::saveDeskGeometry(sim::deskGeometry(so.desk), out + "/desk.yml");
  sim::writeTruthJson(r.truth, out + "/truth.json");
  std::cout << "scene " << seed << " at " << light.lux << " lx: " << r.truth.books.size()
            << " books, " << r.truth.clutter_count << " other objects -> " << out << "\n";
  return 0;
}

}  // namespace rovis::cli
