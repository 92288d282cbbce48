#pragma once
// The simulated library desk and stereo rig: the product's default device, the test oracle and
// the evaluation bench. Everything is deterministic for a given seed.
//
// World frame (the robot base): X forward, Y to the user's left, Z up, metres.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "common/object_frame.h"
#include "common/quad.h"
#include "roi/desk_geometry.h"

namespace rovis::sim {

// Pan-tilt head with a stereo camera (a Bumblebee2-like rig).
struct RigOptions {
  cv::Size image_size{1024, 768};
  double focal_px = 820.0;       // both cameras, square pixels, principal point at the centre
  double baseline_m = 0.12;      // left to right camera centre
  cv::Vec3d head_position{0.0, 0.0, 0.85};  // pan-tilt rotation centre, world metres
  double pan_deg = 0.0;          // about world Z, positive turns the view to the left (+Y)
  double tilt_deg = -50.0;       // about the head's Y axis, negative looks down
  double k1 = 0.0;               // radial distortion of both lenses; 0 writes no K/D
  void check() const;            // throws rovis::Error(kBadArgument)
  // The same rig with another sensor: focal_px scaled with the width, so the horizontal field
  // of view stays (other resolutions for the chain; each side must be in [1, 8192]).
  RigOptions withImageSize(cv::Size size) const;
};

// Projection matrices for the rig at its current pan/tilt (world = robot base).
camera::StereoCalibration rigCalibration(const RigOptions& rig);

struct DeskLayout {
  double x_near = 0.40, x_far = 1.00;     // desk top extent along X
  double y_right = -0.45, y_left = 0.45;  // and along Y
  double top_z = 0.0;                     // desk top height
  cv::Point2d marker_centre{0.55, 0.38};  // on the left side of the desk
  double marker_size_m = 0.08;            // black square; printed on white paper 1.25x larger
  int marker_id = 0;                      // ArUco DICT_4X4_50; upright as seen from the robot
  // false: the marker (and its paper) is not drawn, for desks without one; the scene's objects
  // are placed as with it (the same seed gives the same books).
  bool draw_marker = true;
  // true: a plain laminate top (one light grey, no grain) instead of wood: a desk the stereo
  // stage cannot measure, and nothing but the books' own borders for the matcher.
  bool plain_top = false;
  void check() const;                     // throws rovis::Error(kBadArgument)
};

// The desk geometry in the marker frame that this layout implies (for the ROI stage).
roi::DeskGeometry deskGeometry(const DeskLayout& desk);

// One book of a fixed collection: what the scene generator otherwise draws at random per book.
struct BookSpec {
  double length_m = 0.24, width_m = 0.17, height_m = 0.03;  // length_m >= width_m
  uint64_t texture_seed = 0;  // cover picture, colours, typeface
  std::string title;
};

// n distinct books (titles, covers, and footprints that differ by >= 1 cm in length or width),
// in the generator's size ranges; deterministic for a seed. The paper's 30 book objects.
std::vector<BookSpec> libraryCatalog(int n = 30, uint64_t seed = 2010);

struct SceneOptions {
  int min_books = 1, max_books = 5;
  // Empty: every book is drawn at random. Otherwise each scene's books are drawn from this list
  // without replacement (at most its size per scene); positions, yaw, stacking and clutter are
  // drawn as without it. Needs at least min_books entries.
  std::vector<BookSpec> catalog;
  double stack_probability = 0.25;  // a book rests on another one (flat, centre over it)
  int max_sheets = 2;               // sheets of paper (A4 / A5) with text lines
  int max_pens = 2;
  double mug_probability = 0.5;
  DeskLayout desk;
  void check() const;
};

enum class ObjectKind { kBook, kSheet, kPen, kMug };

// One object on the desk, as generated; the renderer turns it into textured faces.
struct DeskObject {
  ObjectKind kind = ObjectKind::kBook;
  int id = 0;                  // books: 0..n-1
  cv::Point2d centre;          // world XY of the footprint centre
  double yaw_deg = 0;          // footprint rotation about Z
  double length_m = 0, width_m = 0, height_m = 0;  // footprint extents (along its x, y) and height
  double base_z = 0;           // bottom face height (desk top, or the top of the book below)
  int rests_on = -1;           // index in Scene::objects of the book it lies on, or -1
  uint64_t texture_seed = 0;   // cover picture, colours, title
  std::string title;
  int catalog_index = -1;      // books from SceneOptions::catalog: index in it; else -1
};

struct Scene {
  uint64_t seed = 0;
  DeskLayout desk;
  std::vector<DeskObject> objects;
};

Scene generateScene(uint64_t seed, const SceneOptions& options = {});

struct Illumination {
  double lux = 500.0;               // mean illuminance on the desk top, 15..1200 expected
  double daylight_fraction = 0.0;   // 0 = overhead artificial light only, 1 = window daylight only
  double window_gradient = 0.6;     // relative daylight change across the desk (window at +Y)
  void check() const;
};

// Fixed camera settings, chosen once at the reference illumination.
struct CameraSettings {
  double reference_lux = 500.0;   // exposure set so that a white page (albedo 0.85) at this
  double white_level = 0.80;      //   illuminance gives this fraction of full scale (linear)
  double gamma = 1.0 / 2.2;       // output encoding
  double full_well_e = 6000.0;    // electrons at full scale: shot noise grows as light falls
  double read_noise_e = 6.0;
  double blur_sigma_px = 0.6;     // optics
  int supersampling = 2;          // anti-aliased edges
  void check() const;             // throws rovis::Error(kBadArgument)
};

struct BookTruth {
  int id = 0;
  Corners3 corners_world;       // top face, same order as corners_left
  Quad corners_left;            // top-left first, clockwise, in the left image (pixels as
  Quad corners_right;           //   delivered, i.e. distorted when k1 != 0); same corners
  cv::Vec3d centre;             // objectFrame(corners_world).origin
  double yaw_deg = 0;           // objectFrame(corners_world).psi_deg
  double thickness_m = 0;
  double occluded_left = 0;     // fraction of the top face hidden by other objects, per image
  double occluded_right = 0;
  double in_image_left = 1;     // fraction of the top face's projected area inside the image
  double in_image_right = 1;    //   (occluded_* counts only the part inside the image)
  bool stacked = false;
  std::string title;
};

struct SceneTruth {
  uint64_t seed = 0;
  double lux = 0, daylight_fraction = 0;
  std::vector<BookTruth> books;
  std::array<cv::Point2d, 4> marker_left, marker_right;  // ArUco corner order, pixels
  Corners3 marker_world;
  int clutter_count = 0;
};

struct StereoRender {
  cv::Mat left, right;  // CV_8UC3, BGR
  SceneTruth truth;
};

StereoRender renderStereo(const Scene& scene, const RigOptions& rig, const Illumination& light,
                          const CameraSettings& camera = {}, uint64_t noise_seed = 1);

// truth.json: {"seed", "lux", "daylight_fraction", "books":[{"id","title","corners_world",
// "corners_left","corners_right","centre","yaw_deg","thickness_m","occluded_left",
// "occluded_right","stacked"}], "marker_left", "marker_right", "marker_world"}; also written and
// optional on reading: "clutter_count" and per book "in_image_left", "in_image_right".
void writeTruthJson(const SceneTruth& truth, const std::string& path);
SceneTruth readTruthJson(const std::string& path);  // throws rovis::Error

}  // namespace rovis::sim
