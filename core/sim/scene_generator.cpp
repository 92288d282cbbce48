// Random library-desk scenes by rejection sampling (deterministic for a seed).
//
// Choices:
//  * Books come first in Scene::objects (id = index), then sheets, pens and the mug.
//  * Flat books keep >= 1 cm from every other object (they may be close, not touching: the
//    Hough stage should see two borders) and >= 3 cm from the marker paper.
//  * A stacked book rests on one lower book (at most one book directly on each book, stacks
//    at most three high); its centre lies >= 2 cm inside the lower book's top face, so it is
//    stable; it hides at most ~33 % of the lower book's top face as seen from the robot (see
//    stackOcclusion) and touches no other object.
//  * Clutter touches nothing (sheets are never under or on books) and keeps >= 1 cm from the
//    marker paper.
//  * When a book cannot be placed within its attempt budget and fewer than min_books are on
//    the desk, the whole scene is drawn again from a derived seed (bounded).
//  * With a catalog, each book is picked (uniformly among those not yet on the desk) before its
//    placement attempts and keeps its size, cover and title through them; without one, the
//    random draws are exactly those made before catalogs existed (scenes stay as they were).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/internal.h"

namespace rovis::sim {
namespace {

using detail::Footprint;
using detail::Rng;

constexpr double kBookGap = 0.01, kBookMarkerGap = 0.03;
constexpr double kClutterGap = 0.005, kClutterMarkerGap = 0.01;
constexpr double kDeskMargin = 0.005;
constexpr double kMaxStackOcclusion = 0.33;
constexpr int kBookAttempts = 400, kClutterAttempts = 150, kRestarts = 40;

const std::vector<std::string>& words() {
  static const std::vector<std::string> w = {
      "Atlas",   "Theory",   "Modern",   "History", "Robots",  "Ocean",   "Light",   "Garden",
      "Silent",  "Stars",    "Vision",   "Systems", "Bremen",  "Winter",  "River",   "Cities",
      "Logic",   "Machine",  "Hidden",   "Empire",  "Letters", "Control", "Music",   "Forest",
      "Signals", "Poems",    "Islands",  "Physics", "Travel",  "Dreams",  "Methods", "North",
      "Storm",   "Memory",   "Language", "Maps",    "Birds",   "Numbers", "Kitchen", "Voyage",
      "Glass",   "Mountain", "Design",   "Colour",  "Paper",   "Stone",   "Anatomy", "Harbour"};
  return w;
}

std::string randomTitle(Rng& rng) {
  const int n = rng.uniformInt(1, 3);
  std::string t;
  for (int i = 0; i < n; ++i) {
    if (i) t += ' ';
    if (i == 1 && n == 3 && rng.chance(0.5)) {
      t += rng.chance(0.5) ? "of" : "and";
      t += ' ';
    }
    t += rng.pick(words());
  }
  return t;
}

// How much of the lower book's top face the upper book hides, seen from the default head
// (0, 0, top_z + 0.85): a raised corner hides the lower plane along the ray behind it, i.e.
// displaced away from the camera by h * d / (camera height above it). A proxy (the generator
// knows no rig) that matches the rendered occlusion to a few per cent for the default view.
double stackOcclusion(const DeskObject& lower, const DeskObject& upper, double top_z) {
  const auto cl = detail::footprintOf(lower).corners(), cu = detail::footprintOf(upper).corners();
  const double plane = lower.base_z + lower.height_m;
  const double top = upper.base_z + upper.height_m;
  const double cam_z = top_z + 0.85;
  if (cam_z <= top + 0.05) return 1.0;
  const double k = (top - plane) / (cam_z - top);
  std::vector<cv::Point2f> pts, hull;
  for (const auto& p : cu) {
    pts.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    pts.emplace_back(static_cast<float>(p.x * (1 + k)), static_cast<float>(p.y * (1 + k)));
  }
  cv::convexHull(pts, hull);
  std::vector<cv::Point2f> ql, inter;
  for (const auto& p : cl) ql.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  const double a = cv::intersectConvexConvex(ql, hull, inter, true);
  return a / (lower.length_m * lower.width_m);
}

struct Placer {
  const SceneOptions& opt;
  Scene& scene;
  Footprint marker;
  std::vector<int> level;     // stack level per object (0 = on the desk)
  std::vector<bool> covered;  // a book already rests on it

  bool clearOfAll(const Footprint& f, double gap, int except) const {
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      if (static_cast<int>(i) == except) continue;
      if (detail::closerThan(f, detail::footprintOf(scene.objects[i]), gap)) return false;
    }
    return true;
  }

  void add(const DeskObject& o, int lvl) {
    scene.objects.push_back(o);
    level.push_back(lvl);
    covered.push_back(false);
  }

  static void setLook(Rng& rng, const BookSpec* spec, DeskObject& b) {
    if (spec) {
      b.texture_seed = spec->texture_seed;
      b.title = spec->title;
    } else {
      b.texture_seed = rng.bits();
      b.title = randomTitle(rng);
    }
  }

  // Places one book (drawn at random, or `spec` from the catalog); false when the attempt
  // budget runs out.
  bool placeBook(Rng& rng, int id, const BookSpec* spec, int catalog_index) {
    const DeskLayout& desk = opt.desk;
    const bool want_stack = !scene.objects.empty() && rng.chance(opt.stack_probability);
    for (int attempt = 0; attempt < kBookAttempts; ++attempt) {
      DeskObject b;
      b.kind = ObjectKind::kBook;
      b.id = id;
      b.catalog_index = catalog_index;
      if (spec) {
        b.length_m = spec->length_m;
        b.width_m = spec->width_m;
        b.height_m = spec->height_m;
      } else {
        b.length_m = rng.uniform(0.17, 0.32);
        b.width_m = rng.uniform(0.11, std::min(0.24, b.length_m));
        b.height_m = rng.uniform(0.012, 0.06);
      }
      b.yaw_deg = rng.uniform(0.0, 180.0);
      const bool stack = want_stack && attempt < kBookAttempts / 2;
      if (stack) {
        const int lower = rng.uniformInt(0, static_cast<int>(scene.objects.size()) - 1);
        const DeskObject& lo = scene.objects[lower];
        if (lo.kind != ObjectKind::kBook || covered[lower] || level[lower] >= 2) continue;
        const double mx = 0.5 * lo.length_m - 0.02, my = 0.5 * lo.width_m - 0.02;
        if (mx <= 0 || my <= 0) continue;
        const double dx = rng.uniform(-mx, mx), dy = rng.uniform(-my, my);
        const double a = detail::deg2rad(lo.yaw_deg);
        b.centre = lo.centre + cv::Point2d(std::cos(a) * dx - std::sin(a) * dy,
                                           std::sin(a) * dx + std::cos(a) * dy);
        b.base_z = lo.base_z + lo.height_m;
        b.rests_on = lower;
        const Footprint f = detail::footprintOf(b);
        if (!detail::insideDesk(f, desk, kDeskMargin)) continue;
        if (detail::closerThan(f, marker, kBookMarkerGap)) continue;
        if (!clearOfAll(f, kBookGap, lower)) continue;
        if (stackOcclusion(lo, b, desk.top_z) > kMaxStackOcclusion) continue;
        setLook(rng, spec, b);
        covered[lower] = true;
        add(b, level[lower] + 1);
        return true;
      }
      b.centre = {rng.uniform(desk.x_near, desk.x_far), rng.uniform(desk.y_right, desk.y_left)};
      b.base_z = desk.top_z;
      const Footprint f = detail::footprintOf(b);
      if (!detail::insideDesk(f, desk, kDeskMargin)) continue;
      if (detail::closerThan(f, marker, kBookMarkerGap)) continue;
      if (!clearOfAll(f, kBookGap, -1)) continue;
      setLook(rng, spec, b);
      add(b, 0);
      return true;
    }
    return false;
  }

  // Places one clutter object of the given shape anywhere clear on the desk.
  bool placeClutter(Rng& rng, DeskObject o) {
    for (int attempt = 0; attempt < kClutterAttempts; ++attempt) {
      o.centre = {rng.uniform(opt.desk.x_near, opt.desk.x_far),
                  rng.uniform(opt.desk.y_right, opt.desk.y_left)};
      o.yaw_deg = o.kind == ObjectKind::kMug ? rng.uniform(0.0, 360.0) : rng.uniform(0.0, 180.0);
      const Footprint f = detail::footprintOf(o);
      if (!detail::insideDesk(f, opt.desk, kDeskMargin)) continue;
      if (detail::closerThan(f, marker, kClutterMarkerGap)) continue;
      if (!clearOfAll(f, kClutterGap, -1)) continue;
      o.base_z = opt.desk.top_z;
      o.texture_seed = rng.bits();
      add(o, 0);
      return true;
    }
    return false;
  }
};

bool drawScene(Rng& rng, const SceneOptions& opt, Scene& scene) {
  Placer p{opt, scene, detail::markerPaper(opt.desk), {}, {}};
  int n_books = rng.uniformInt(opt.min_books, opt.max_books);
  std::vector<int> left_in_catalog(opt.catalog.size());
  for (size_t i = 0; i < opt.catalog.size(); ++i) left_in_catalog[i] = static_cast<int>(i);
  if (!opt.catalog.empty()) n_books = std::min(n_books, static_cast<int>(opt.catalog.size()));
  for (int i = 0; i < n_books; ++i) {
    const BookSpec* spec = nullptr;
    int catalog_index = -1;
    if (!left_in_catalog.empty()) {
      const int k = rng.uniformInt(0, static_cast<int>(left_in_catalog.size()) - 1);
      catalog_index = left_in_catalog[k];
      left_in_catalog.erase(left_in_catalog.begin() + k);
      spec = &opt.catalog[catalog_index];
    }
    if (!p.placeBook(rng, static_cast<int>(scene.objects.size()), spec, catalog_index)) {
      if (static_cast<int>(scene.objects.size()) < opt.min_books) return false;
      break;
    }
  }
  const int n_sheets = rng.uniformInt(0, opt.max_sheets);
  for (int i = 0; i < n_sheets; ++i) {
    DeskObject s;
    s.kind = ObjectKind::kSheet;
    const bool a4 = rng.chance(0.5);
    s.length_m = a4 ? 0.297 : 0.210;
    s.width_m = a4 ? 0.210 : 0.148;
    s.height_m = 0.0003;
    s.title = a4 ? "A4" : "A5";
    s.id = i;
    p.placeClutter(rng, s);
  }
  const int n_pens = rng.uniformInt(0, opt.max_pens);
  for (int i = 0; i < n_pens; ++i) {
    DeskObject pen;
    pen.kind = ObjectKind::kPen;
    pen.length_m = rng.uniform(0.13, 0.15);
    pen.width_m = rng.uniform(0.008, 0.012);
    pen.height_m = pen.width_m;
    pen.id = i;
    p.placeClutter(rng, pen);
  }
  if (rng.chance(opt.mug_probability)) {
    DeskObject mug;
    mug.kind = ObjectKind::kMug;
    mug.length_m = mug.width_m = 2 * detail::kMugRadius;
    mug.height_m = detail::kMugHeight;
    p.placeClutter(rng, mug);
  }
  return true;
}

}  // namespace

std::string detail::randomBookTitle(Rng& rng) { return randomTitle(rng); }

Scene generateScene(uint64_t seed, const SceneOptions& options) {
  options.check();
  for (int restart = 0; restart < kRestarts; ++restart) {
    Rng rng(detail::mixSeed(seed, static_cast<uint64_t>(restart)));
    Scene scene;
    scene.seed = seed;
    scene.desk = options.desk;
    if (drawScene(rng, options, scene)) return scene;
  }
  throw Error(ErrorCode::kBadArgument,
              "generateScene: could not place min_books = " + std::to_string(options.min_books) +
                  " books on the desk; lower min_books or enlarge the desk");
}

}  // namespace rovis::sim
