// Turns a Scene into textured planar faces and shadow-casting hulls.
//
// Choices: bottom faces are never built (the camera is always above the desk top); the room is
// a floor kDeskHeight below the desk top and a wall kWallDistance behind the desk's far edge,
// so pixels beyond the desk see plausible dark surroundings instead of a void. Texel sizes are
// about one supersampled pixel at the default distance (0.5 mm on objects, 1 mm on the desk),
// so the renderer rarely minifies a texture. Every face owns its texture buffer: lighting is
// baked in place, so two faces must never share one Mat.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/internal.h"
#include "sim/textures.h"

namespace rovis::sim::detail {
namespace {

constexpr double kCoverTexel = 0.0005;   // book covers, sheets use 0.4 mm
constexpr double kSideTexelU = 0.0005;   // along a side face
constexpr double kSideTexelV = 0.00035;  // across a side face (page stripes)
constexpr double kDeskTexel = 0.001, kDeskSideTexel = 0.002;
constexpr double kFloorTexel = 0.005, kWallTexel = 0.008;

cv::Size texels(double lu, double lv, double tu, double tv) {
  return {std::max(2, static_cast<int>(std::lround(lu / tu))),
          std::max(2, static_cast<int>(std::lround(lv / tv)))};
}

// A yawed box standing on base_z.
struct Box {
  cv::Point2d c;
  double yaw = 0, L = 0, W = 0, H = 0, base = 0;
  cv::Vec3d dir(double x, double y, double z) const {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    return {cs * x - sn * y, sn * x + cs * y, z};
  }
  cv::Vec3d at(double x, double y, double z) const {
    return cv::Vec3d(c.x, c.y, base) + dir(x, y, z);
  }
};

Face makeFace(const cv::Vec3d& o, const cv::Vec3d& u, const cv::Vec3d& v, const cv::Vec3d& n,
              int owner) {
  Face f;
  f.origin = o;
  f.u = u;
  f.v = v;
  f.normal = cv::normalize(n);
  f.owner = owner;
  f.receiver = f.normal[2] > 0.99;
  return f;
}

// Adds the top face and the four sides (textures left empty): indices top, +x, -x, +y, -y.
std::array<int, 5> addBox(World& w, int owner, const Box& b) {
  std::array<int, 5> idx;
  idx[0] = static_cast<int>(w.faces.size());
  w.faces.push_back(makeFace(b.at(b.L / 2, b.W / 2, b.H), b.dir(0, -b.W, 0), b.dir(-b.L, 0, 0),
                             {0, 0, 1}, owner));
  // Side faces: u = n x (-z) so the texture is upright and unmirrored seen from outside.
  const double ns[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3d n = b.dir(ns[k][0], ns[k][1], 0);
    const double len = ns[k][0] != 0 ? b.W : b.L;
    const cv::Vec3d u = n.cross(cv::Vec3d(0, 0, -1)) * len;
    const cv::Vec3d top_centre = b.at(ns[k][0] * b.L / 2, ns[k][1] * b.W / 2, b.H);
    idx[k + 1] = static_cast<int>(w.faces.size());
    w.faces.push_back(makeFace(top_centre - 0.5 * u, u, {0, 0, -b.H}, n, owner));
  }
  Occluder occ;
  occ.owner = owner;
  for (double z : {0.0, b.H})
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) occ.points.push_back(b.at(sx * b.L, sy * b.W, z));
  w.occluders.push_back(occ);
  return idx;
}

double faceLenU(const Face& f) { return cv::norm(f.u); }
double faceLenV(const Face& f) { return cv::norm(f.v); }

void addBook(World& w, int index, const DeskObject& o) {
  const BookLook look = bookLook(o.texture_seed);
  Box b{o.centre, deg2rad(o.yaw_deg + (look.flip ? 180.0 : 0.0)), o.length_m, o.width_m, o.height_m,
        o.base_z};
  const auto idx = addBox(w, index, b);
  Face& top = w.faces[idx[0]];
  top.albedo = bookCover(look, o.title, texels(b.W, b.L, kCoverTexel, kCoverTexel), kCoverTexel);
  // +y is the spine, the other three sides show the pages.
  for (int k = 1; k < 5; ++k) {
    Face& f = w.faces[idx[k]];
    const cv::Size t = texels(faceLenU(f), faceLenV(f), kSideTexelU, kSideTexelV);
    f.albedo = k == 3 ? bookSpine(look, o.title, t, kSideTexelV / kSideTexelU)
                      : bookPages(look, t, kSideTexelV, k);
  }
  w.top_face[index] = idx[0];
}

void addSheet(World& w, int index, const DeskObject& o) {
  Box b{o.centre, deg2rad(o.yaw_deg), o.length_m, o.width_m, o.height_m, o.base_z};
  const auto idx = addBox(w, index, b);
  w.occluders.pop_back();  // 0.3 mm of paper casts no visible shadow
  const double texel = 0.0004;
  w.faces[idx[0]].albedo = sheetTexture(o.texture_seed, texels(b.W, b.L, texel, texel), texel);
  const cv::Vec3f paper = w.faces[idx[0]].albedo.at<cv::Vec3f>(0, 0);
  for (int k = 1; k < 5; ++k) {
    Face& f = w.faces[idx[k]];
    f.albedo = cv::Mat(cv::Size(std::max(2, static_cast<int>(faceLenU(f) / 0.002)), 2), CV_32FC3,
                       cv::Scalar(paper[0], paper[1], paper[2]) * 0.9);
  }
  w.top_face[index] = idx[0];
}

void addPen(World& w, int index, const DeskObject& o) {
  Box b{o.centre, deg2rad(o.yaw_deg), o.length_m, o.width_m, o.height_m, o.base_z};
  const auto idx = addBox(w, index, b);
  const double t = 0.0005;
  cv::Mat top = penTexture(o.texture_seed, texels(b.L, b.W, t, t), true);
  w.faces[idx[0]].albedo = top.t();  // top: rows along the pen, row 0 at the tip (+x)
  const cv::Mat side = penTexture(o.texture_seed, texels(b.L, b.H, t, t), false);
  w.faces[idx[3]].albedo = side;  // +y: cols from +x (tip) to -x
  cv::flip(side, w.faces[idx[4]].albedo, 1);
  w.faces[idx[1]].albedo = side(cv::Rect(0, 0, 2, side.rows)).clone();
  w.faces[idx[2]].albedo = side(cv::Rect(side.cols - 2, 0, 2, side.rows)).clone();
  w.top_face[index] = idx[0];
}

void addMug(World& w, int index, const DeskObject& o) {
  const double r = kMugRadius, h = kMugHeight, yaw = deg2rad(o.yaw_deg);
  const cv::Vec3d c(o.centre.x, o.centre.y, o.base_z);
  auto vertex = [&](int k, double z) {
    const double a = yaw + 2 * kPi * k / kMugSides;
    return c + cv::Vec3d(r * std::cos(a), r * std::sin(a), z);
  };
  const double texel = 0.0005;
  const cv::Mat wrap = mugWrapTexture(o.texture_seed, texels(2 * kPi * r, h, texel, texel));
  Occluder occ;
  occ.owner = index;
  for (int k = 0; k < kMugSides; ++k) {
    const cv::Vec3d p0 = vertex(k, h), p1 = vertex(k + 1, h);
    const double am = yaw + 2 * kPi * (k + 0.5) / kMugSides;
    Face f = makeFace(p0, p1 - p0, {0, 0, -h}, {std::cos(am), std::sin(am), 0}, index);
    f.cylinder = true;
    f.axis = o.centre;
    const int x0 = wrap.cols * k / kMugSides, x1 = wrap.cols * (k + 1) / kMugSides;
    f.albedo = wrap(cv::Rect(x0, 0, std::max(2, x1 - x0), wrap.rows)).clone();
    w.faces.push_back(f);
    occ.points.push_back(vertex(k, 0));
    occ.points.push_back(vertex(k, h));
  }
  w.occluders.push_back(occ);
  // Open top: rim and interior painted on a square face, cut to the 24-gon.
  Face top = makeFace(c + cv::Vec3d(r, r, h), {0, -2 * r, 0}, {-2 * r, 0, 0}, {0, 0, 1}, index);
  for (int k = 0; k < kMugSides; ++k) {
    const cv::Vec3d p = vertex(k, h);
    top.polygon.emplace_back((c[1] + r - p[1]) / (2 * r), (c[0] + r - p[0]) / (2 * r));
  }
  top.albedo = mugTopTexture(o.texture_seed, static_cast<int>(2 * r / texel), 0.1);
  w.top_face[index] = static_cast<int>(w.faces.size());
  w.faces.push_back(top);
  // Handle: two arms and a grip, boxes pointing radially along the mug's yaw.
  const cv::Scalar colour = mugColour(o.texture_seed);
  const double reach = kMugHandleReach, th = 0.011, wd = 0.012;
  const double radial[3][4] = {// radial start, end, z0, z1
                               {r - 0.004, r + reach, 0.063, 0.063 + th},
                               {r - 0.004, r + reach, 0.02, 0.02 + th},
                               {r + reach - 0.01, r + reach, 0.02, 0.063 + th}};
  for (const auto& p : radial) {
    const double mid = 0.5 * (p[0] + p[1]);
    Box b{o.centre + cv::Point2d(std::cos(yaw) * mid, std::sin(yaw) * mid),
          yaw,
          p[1] - p[0],
          wd,
          p[3] - p[2],
          o.base_z + p[2]};
    const auto idx = addBox(w, index, b);
    for (int k : idx) {
      Face& f = w.faces[k];
      f.albedo = plainTexture(colour, texels(faceLenU(f), faceLenV(f), 0.001, 0.001),
                              mixSeed(o.texture_seed, k));
    }
  }
}

void addRoom(World& w, const Scene& scene) {
  const DeskLayout& d = scene.desk;
  const uint64_t seed = mixSeed(scene.seed, 0x400);
  const double dx = d.x_far - d.x_near, dy = d.y_left - d.y_right;
  // Marker paper, a hair above the desk top.
  const double paper = kMarkerPaperScale * d.marker_size_m;
  const double mz = d.top_z + kMarkerPaperZ;
  Face marker = makeFace({d.marker_centre.x + paper / 2, d.marker_centre.y + paper / 2, mz},
                         {0, -paper, 0}, {-paper, 0, 0}, {0, 0, 1}, kOwnerMarker);
  marker.albedo = markerTexture(d.marker_id, 300);
  if (d.draw_marker) w.faces.push_back(marker);
  // Desk: top and four sides.
  Face top =
      makeFace({d.x_far, d.y_left, d.top_z}, {0, -dy, 0}, {-dx, 0, 0}, {0, 0, 1}, kOwnerDesk);
  top.albedo = d.plain_top ? cv::Mat(texels(dy, dx, kDeskTexel, kDeskTexel), CV_32FC3, cv::Scalar(0.45, 0.45, 0.43))
                           : deskTopTexture(seed, texels(dy, dx, kDeskTexel, kDeskTexel), kDeskTexel);
  top.ambient_occlusion = true;
  w.faces.push_back(top);
  const double H = kDeskHeight;
  const cv::Vec3d down(0, 0, -H);
  const int band = static_cast<int>(0.025 / kDeskSideTexel);
  const Face sides[4] = {
      makeFace({d.x_near, d.y_left, d.top_z}, {0, -dy, 0}, down, {-1, 0, 0}, kOwnerDesk),
      makeFace({d.x_far, d.y_right, d.top_z}, {0, dy, 0}, down, {1, 0, 0}, kOwnerDesk),
      makeFace({d.x_far, d.y_left, d.top_z}, {-dx, 0, 0}, down, {0, 1, 0}, kOwnerDesk),
      makeFace({d.x_near, d.y_right, d.top_z}, {dx, 0, 0}, down, {0, -1, 0}, kOwnerDesk)};
  for (int k = 0; k < 4; ++k) {
    Face f = sides[k];
    f.albedo = deskSideTexture(mixSeed(seed, k),
                               texels(faceLenU(f), H, kDeskSideTexel, kDeskSideTexel), band);
    w.faces.push_back(f);
  }
  Occluder desk;
  desk.owner = kOwnerDesk;
  for (double x : {d.x_near, d.x_far})
    for (double y : {d.y_right, d.y_left})
      for (double z : {d.top_z, d.top_z - H}) desk.points.emplace_back(x, y, z);
  w.occluders.push_back(desk);
  // Floor and the wall behind the desk.
  const double fz = d.top_z - H;
  const double x0 = d.x_near - 1.0, x1 = d.x_far + kWallDistance;
  const double y0 = d.y_right - 1.6, y1 = d.y_left + 1.6;
  Face floor =
      makeFace({x1, y1, fz}, {0, -(y1 - y0), 0}, {-(x1 - x0), 0, 0}, {0, 0, 1}, kOwnerFloor);
  floor.albedo =
      floorTexture(seed, texels(y1 - y0, x1 - x0, kFloorTexel, kFloorTexel), kFloorTexel);
  w.faces.push_back(floor);
  const double wall_h = 2.6;
  Face wall =
      makeFace({x1, y1, fz + wall_h}, {0, -(y1 - y0), 0}, {0, 0, -wall_h}, {-1, 0, 0}, kOwnerWall);
  wall.albedo = wallTexture(seed, texels(y1 - y0, wall_h, kWallTexel, kWallTexel),
                            static_cast<int>(0.08 / kWallTexel));
  w.faces.push_back(wall);
}

}  // namespace

World buildWorld(const Scene& scene) {
  World w;
  const int n = static_cast<int>(scene.objects.size());
  w.top_face.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    const DeskObject& o = scene.objects[i];
    switch (o.kind) {
      case ObjectKind::kBook:
        addBook(w, i, o);
        break;
      case ObjectKind::kSheet:
        addSheet(w, i, o);
        break;
      case ObjectKind::kPen:
        addPen(w, i, o);
        break;
      case ObjectKind::kMug:
        addMug(w, i, o);
        break;
    }
  }
  addRoom(w, scene);
  return w;
}

}  // namespace rovis::sim::detail
