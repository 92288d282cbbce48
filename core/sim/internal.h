#pragma once
// Declarations shared by the simulator's translation units. Not part of the public API.
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::sim::detail {

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }

inline void require(bool ok, const std::string& message) {
  if (!ok) throw Error(ErrorCode::kBadArgument, message);
}

// ---- Random numbers -----------------------------------------------------------------------
// std::mt19937_64's output sequence is fixed by the standard; the distributions of <random> are
// not, so all conversions to reals are done here from raw 64-bit draws.
inline uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
// Derives an independent seed for a sub-stream (e.g. per object, per camera).
inline uint64_t mixSeed(uint64_t a, uint64_t b) {
  return splitmix64(splitmix64(a) ^ (b * 0xD6E8FEB86659FD93ull + 0x632BE59BD9B4E019ull));
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(splitmix64(seed)) {}
  uint64_t bits() { return engine_(); }
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int uniformInt(int lo, int hi) {  // inclusive
    const int v = lo + static_cast<int>(uniform() * (hi - lo + 1));
    return v > hi ? hi : v;
  }
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[uniformInt(0, static_cast<int>(v.size()) - 1)];
  }

 private:
  std::mt19937_64 engine_;
};

// A title of one to three words ("Hidden Cities", "Maps of Winter"); scene_generator.cpp.
std::string randomBookTitle(Rng& rng);

// ---- Cameras ----------------------------------------------------------------------------------
struct PinholeCamera {
  cv::Matx33d K;     // ideal intrinsics, pixels of the delivered image
  cv::Matx33d R_cw;  // camera_from_world rotation
  cv::Vec3d t_cw;    // camera_from_world translation
  cv::Vec3d centre;  // camera centre, world
  cv::Size size;
  double k1 = 0;  // radial distortion of the delivered image
  cv::Matx34d P() const;
  cv::Point2d projectIdeal(const cv::Vec3d& X) const;
  cv::Point2d projectDelivered(const cv::Vec3d& X) const;  // with distortion
  cv::Point2d distort(const cv::Point2d& ideal) const;
};
std::array<PinholeCamera, 2> rigCameras(const RigOptions& rig);  // left, right

// ---- Scene geometry -----------------------------------------------------------------------------
constexpr double kMugRadius = 0.04, kMugHeight = 0.095;
constexpr int kMugSides = 24;
constexpr double kMugHandleReach = 0.032;  // handle's outer extent beyond the mug wall
constexpr double kMarkerPaperScale = 1.25;
constexpr double kMarkerPaperZ = 0.0001;  // the marker paper's surface above the desk top
constexpr double kDeskHeight = 0.74;      // desk top above the floor
constexpr double kWallDistance = 1.5;     // wall behind the desk's far edge

// Rotated rectangle on the desk plane.
struct Footprint {
  cv::Point2d c;
  double yaw_rad = 0, hl = 0, hw = 0;  // half length (local x), half width (local y)
  // Counter-clockwise seen from above: (+x,+y), (-x,+y), (-x,-y), (+x,-y) in local axes.
  std::array<cv::Point2d, 4> corners() const;
};
Footprint footprintOf(const DeskObject& o);  // mugs: a square that encloses the handle
Footprint markerPaper(const DeskLayout& desk);
// True when the two rectangles come closer than `gap` (separating-axis test, conservative).
bool closerThan(const Footprint& a, const Footprint& b, double gap);
bool insideDesk(const Footprint& f, const DeskLayout& desk, double margin);
// The four top-face corners of a box-shaped object, world, counter-clockwise seen from above.
std::array<cv::Vec3d, 4> topCorners(const DeskObject& o);
void checkScene(const Scene& scene);

// ---- World: textured planar faces -------------------------------------------------------------
constexpr int kOwnerDesk = -1, kOwnerFloor = -2, kOwnerWall = -3, kOwnerMarker = -4;

struct Face {
  // point(s, t) = origin + s * u + t * v for s, t in [0, 1]. The texture covers that
  // parallelogram (u, v orthogonal here): texel (a, b) has its centre at
  // s = (a + 0.5) / cols, t = (b + 0.5) / rows.
  cv::Vec3d origin, u, v;
  cv::Vec3d normal;                  // outward unit normal (for culling and shading)
  std::vector<cv::Point2d> polygon;  // convex outline in (s, t); empty = the whole rectangle
  cv::Mat albedo;                    // CV_32FC3, linear BGR reflectance
  cv::Mat lit;                       // CV_32FC3, linear sensor value (albedo * exposure * E);
                                     //   baked in place: shares albedo's buffer
  int owner = kOwnerDesk;            // index into Scene::objects, or a kOwner* constant
  bool receiver = false;             // up-facing: receives cast shadows
  bool cylinder = false;             // smooth normals about a vertical axis (mug sides)
  cv::Point2d axis;                  //   through this world XY
  bool ambient_occlusion = false;    // desk top: darkened around object footprints
};

// A convex set of points that casts a shadow (the convex hull of `points`).
struct Occluder {
  int owner = kOwnerDesk;
  std::vector<cv::Vec3d> points;
};

struct World {
  std::vector<Face> faces;
  std::vector<Occluder> occluders;
  std::vector<int> top_face;  // per Scene object: index of its top face in `faces`
};

World buildWorld(const Scene& scene);
void bakeLighting(World& world, const Scene& scene, const Illumination& light,
                  const CameraSettings& camera);
// Linear value of pixels that see no face (a dim room beyond the modelled geometry).
float backgroundValue(const Illumination& light, const CameraSettings& camera);

// ---- Rendering ----------------------------------------------------------------------------------
struct Raster {
  cv::Mat image;                       // CV_32FC3 linear, cam.size (supersampled, box-averaged)
  std::vector<int> visible_pixels;     // per face: supersampled pixels it wins in count_roi
  std::vector<int> inside_pixels;      // per face: pixel centres inside its polygon, count_roi
  std::vector<double> projected_area;  // per face: projected polygon area (supersampled
                                       //   pixels), 0 if culled
};
// Renders in horizontal strips (small, cache-resident buffers; the full supersampled image is
// never held). count_roi is given in supersampled pixels.
Raster rasterize(const World& world, const PinholeCamera& cam, int supersampling, float background,
                 const cv::Rect& count_roi);

// For a camera with k1 != 0: for each delivered (distorted) pixel, where to sample an ideal
// pinhole image rendered with `margin` extra pixels on every side (so barrel distortion,
// which sees a wider field than the ideal image, has content to sample).
struct DistortionMap {
  cv::Mat map_x, map_y;  // CV_32F, delivered size, coordinates in the enlarged ideal image
  int margin = 0;
};
std::shared_ptr<const DistortionMap> distortionMap(const PinholeCamera& cam);  // cached
// Linear image (CV_32FC3) -> 8-bit BGR through shot and read noise, clipping and gamma.
cv::Mat applySensor(const cv::Mat& linear, const CameraSettings& camera, uint64_t seed);

}  // namespace rovis::sim::detail
