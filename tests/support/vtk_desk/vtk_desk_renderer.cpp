#include "vtk_desk/vtk_desk_renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCylinderSource.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>
#include <vtkTransform.h>
#include <vtkWindowToImageFilter.h>

#include "common/error.h"
#include "vtk_desk/vtk_desk_textures.h"

namespace rovis::testing {
namespace {

constexpr double kAmbient = 0.18;      // diffuse light from the room, relative to the lamp
constexpr double kDirect = 0.62;       // direct light on the desk's centre
constexpr double kWhitePage = 0.85;    // the albedo that the exposure puts at white_level
constexpr double kWhiteLevel = 0.80;
constexpr double kTexel = 0.0005;      // covers and sides, metres per texel
constexpr double kDeskTexel = 0.001;

vtkSmartPointer<vtkTexture> makeTexture(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(rgb.cols, rgb.rows, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(img->GetScalarPointer());
  // VTK's texture row 0 is t = 0, the bottom: the Mat's last row.
  for (int y = 0; y < rgb.rows; ++y)
    std::copy_n(rgb.ptr<unsigned char>(rgb.rows - 1 - y), 3 * rgb.cols, dst + 3 * y * rgb.cols);
  auto tex = vtkSmartPointer<vtkTexture>::New();
  tex->SetInputData(img);
  tex->InterpolateOn();
  tex->MipmapOn();
  tex->SetMaximumAnisotropicFiltering(8);
  tex->RepeatOff();
  tex->EdgeClampOn();
  return tex;
}

// A textured quad: o is the texture's top-left corner, u runs along its columns, v down its rows.
vtkSmartPointer<vtkActor> quad(const cv::Vec3d& o, const cv::Vec3d& u, const cv::Vec3d& v,
                               const cv::Mat& texture, double specular = 0.02, double power = 10) {
  vtkNew<vtkPoints> pts;
  // Counter-clockwise seen from the side the normal v x u points to (OpenGL's front face).
  const cv::Vec3d c[4] = {o, o + v, o + u + v, o + u};
  for (const auto& p : c) pts->InsertNextPoint(p[0], p[1], p[2]);
  vtkNew<vtkFloatArray> tc;
  tc->SetNumberOfComponents(2);
  tc->InsertNextTuple2(0, 1);
  tc->InsertNextTuple2(0, 0);
  tc->InsertNextTuple2(1, 0);
  tc->InsertNextTuple2(1, 1);
  cv::Vec3d n = cv::normalize(v.cross(u));  // outwards for the faces built below
  vtkNew<vtkFloatArray> normals;
  normals->SetNumberOfComponents(3);
  for (int k = 0; k < 4; ++k) normals->InsertNextTuple3(n[0], n[1], n[2]);
  vtkNew<vtkCellArray> cells;
  const vtkIdType ids[4] = {0, 1, 2, 3};
  cells->InsertNextCell(4, ids);
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->SetPolys(cells);
  pd->GetPointData()->SetTCoords(tc);
  pd->GetPointData()->SetNormals(normals);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(pd);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetTexture(makeTexture(texture));
  vtkProperty* p = actor->GetProperty();
  p->SetColor(1, 1, 1);
  p->SetAmbient(kAmbient);
  p->SetDiffuse(1.0);
  p->SetSpecular(specular);
  p->SetSpecularPower(power);
  p->BackfaceCullingOn();
  return actor;
}

cv::Size texels(double lu, double lv, double t) {
  return {std::max(2, static_cast<int>(std::lround(lu / t))),
          std::max(2, static_cast<int>(std::lround(lv / t)))};
}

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

// An object's footprint box, turned by extra_yaw_deg more than the object (a book's cover drawn
// from its other end).
Box boxOf(const sim::DeskObject& o, double extra_yaw_deg = 0) {
  return {o.centre, (o.yaw_deg + extra_yaw_deg) * CV_PI / 180.0, o.length_m, o.width_m, o.height_m,
          o.base_z};
}

// Shadows, baked into the textures of the horizontal faces that receive them (desk top,
// sheets, covers under other books): each caster's hull projected from each light onto the
// receiver's plane, blurred into a penumbra, and the texture scaled by
// (ambient + unshadowed direct) / (ambient + direct). VTK's own shadow maps
// (vtkShadowMapPass) left the whole desk dark or ghosted under Mesa here.
struct Lamp {
  cv::Vec3d position;
  double share = 1;  // of kDirect
};
struct Caster {
  int owner = -1;  // index of the scene object
  std::vector<cv::Vec3d> points;
};
struct Shading {
  std::vector<Lamp> lamps;
  std::vector<Caster> casters;
  bool on = true;
};

// tex maps o + (col / cols) u + (row / rows) v; the face is horizontal at o's height; owner is the
// receiving object (-1 for the desk), which casts nothing on itself.
void bakeShadows(cv::Mat* tex, const cv::Vec3d& o, const cv::Vec3d& u, const cv::Vec3d& v,
                 int owner, const Shading& sh) {
  if (!sh.on || sh.lamps.empty()) return;
  const double z = o[2];
  const double uu = u.dot(u), vv = v.dot(v);
  cv::Mat lit(tex->size(), CV_32FC1, cv::Scalar(kAmbient));
  for (const Lamp& lamp : sh.lamps) {
    cv::Mat shadow = cv::Mat::zeros(tex->size(), CV_8UC1);
    for (const Caster& c : sh.casters) {
      if (c.owner == owner) continue;
      std::vector<cv::Point2f> px;
      bool above = false;
      for (cv::Vec3d p : c.points) {
        if (p[2] >= lamp.position[2]) { above = false; px.clear(); break; }
        // Casters are upright prisms: only their part above the receiver's plane counts.
        p[2] = std::max(p[2], z);
        if (p[2] > z + 1e-4) above = true;
        const double k = (z - lamp.position[2]) / (p[2] - lamp.position[2]);
        const cv::Vec3d q = lamp.position + k * (p - lamp.position) - o;
        px.emplace_back(static_cast<float>(q.dot(u) / uu * tex->cols),
                        static_cast<float>(q.dot(v) / vv * tex->rows));
      }
      if (!above || px.size() < 3) continue;
      std::vector<cv::Point2f> hull;
      cv::convexHull(px, hull);
      std::vector<cv::Point> ipx;
      for (const auto& h : hull) ipx.emplace_back(cvRound(h.x * 8), cvRound(h.y * 8));
      cv::fillConvexPoly(shadow, ipx, cv::Scalar(255), cv::LINE_AA, 3);
    }
    cv::Mat f;
    shadow.convertTo(f, CV_32FC1, 1.0 / 255.0);
    // Penumbra of a lamp some 10 cm across: about 2-3 mm at a book's height.
    const double texel = std::sqrt(uu) / tex->cols;
    cv::GaussianBlur(f, f, {0, 0}, std::max(0.5, 0.0015 / texel));
    lit += kDirect * lamp.share * (1.0f - f);
  }
  lit *= 1.0 / (kAmbient + kDirect);
  cv::Mat t;
  tex->convertTo(t, CV_32FC3);
  cv::Mat l3;
  cv::cvtColor(lit, l3, cv::COLOR_GRAY2BGR);
  t = t.mul(l3);
  t.convertTo(*tex, CV_8UC3);
}

std::vector<cv::Vec3d> boxPoints(const sim::DeskObject& o) {
  std::vector<cv::Vec3d> pts;
  if (o.kind == sim::ObjectKind::kMug) {
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * CV_PI * k / 24, r = o.length_m / 2;
      for (double z : {o.base_z, o.base_z + o.height_m})
        pts.emplace_back(o.centre.x + r * std::cos(a), o.centre.y + r * std::sin(a), z);
    }
    return pts;
  }
  const Box b = boxOf(o);
  for (double z : {0.0, b.H})
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) pts.push_back(b.at(sx * b.L, sy * b.W, z));
  return pts;
}

void addBook(vtkRenderer* r, const sim::DeskObject& o, int index, uint64_t scene_seed,
             const Shading& sh) {
  const uint64_t seed = o.texture_seed * 2654435761u + scene_seed;
  const vtk_tex::CoverLook look = vtk_tex::coverLook(seed);
  // The cover's top edge (texture row 0) at one of the two short ends, chosen per book.
  const bool flip = (seed >> 7) & 1;
  const Box b = boxOf(o, flip ? 180.0 : 0.0);
  // Top: texture rows along the length (from +x to -x), columns from +y to -y.
  cv::Mat cov = vtk_tex::cover(look, o.title, texels(b.W, b.L, kTexel), seed);
  bakeShadows(&cov, b.at(b.L / 2, b.W / 2, b.H), b.dir(0, -b.W, 0), b.dir(-b.L, 0, 0), index, sh);
  r->AddActor(quad(b.at(b.L / 2, b.W / 2, b.H), b.dir(0, -b.W, 0), b.dir(-b.L, 0, 0), cov,
                   look.glossy ? 0.25 : 0.03, look.glossy ? 40 : 8));
  // Sides, seen from outside: u = n x (-z); the spine (-y here) differs from the page edges.
  const double ns[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const double board = std::min(0.4, 0.0018 / std::max(1e-3, b.H));
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3d n = b.dir(ns[k][0], ns[k][1], 0);
    const double len = ns[k][0] != 0 ? b.W : b.L;
    const cv::Vec3d u = n.cross(cv::Vec3d(0, 0, -1)) * len;
    const cv::Vec3d top_centre = b.at(ns[k][0] * b.L / 2, ns[k][1] * b.W / 2, b.H);
    const cv::Size t = texels(len, b.H, kTexel * 0.7);
    const cv::Mat tex = k == 3 ? vtk_tex::spine(look, o.title, t)
                               : vtk_tex::pages(look, t, board, seed + k);
    r->AddActor(quad(top_centre - 0.5 * u, u, {0, 0, -b.H}, tex));
  }
}

void addSheet(vtkRenderer* r, const sim::DeskObject& o, int index, const Shading& sh) {
  const Box b = boxOf(o);
  cv::Mat tex = vtk_tex::sheet(texels(b.W, b.L, 0.0004), o.texture_seed);
  bakeShadows(&tex, b.at(b.L / 2, b.W / 2, b.H), b.dir(0, -b.W, 0), b.dir(-b.L, 0, 0), index, sh);
  r->AddActor(quad(b.at(b.L / 2, b.W / 2, b.H), b.dir(0, -b.W, 0), b.dir(-b.L, 0, 0), tex, 0.01, 5));
}

vtkSmartPointer<vtkActor> cylinder(double radius, double height, int sides,
                                   vtkTransform* transform, const cv::Scalar& rgb, double specular) {
  vtkNew<vtkCylinderSource> src;
  src->SetRadius(radius);
  src->SetHeight(height);
  src->SetResolution(sides);
  src->CappingOn();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(src->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetUserTransform(transform);
  vtkProperty* p = actor->GetProperty();
  p->SetColor(rgb[0], rgb[1], rgb[2]);
  p->SetAmbient(kAmbient);
  p->SetDiffuse(1.0);
  p->SetSpecular(specular);
  p->SetSpecularPower(30);
  return actor;
}

void addPen(vtkRenderer* r, const sim::DeskObject& o) {
  cv::RNG rng(o.texture_seed + 99);
  vtkNew<vtkTransform> t;  // the cylinder's axis is its Y: turn it onto the pen's length
  t->Translate(o.centre.x, o.centre.y, o.base_z + o.width_m / 2);
  t->RotateZ(o.yaw_deg - 90.0);
  r->AddActor(cylinder(o.width_m / 2, o.length_m, 16, t,
                       {rng.uniform(0.02, 0.8), rng.uniform(0.02, 0.8), rng.uniform(0.02, 0.8)}, 0.3));
}

void addMug(vtkRenderer* r, const sim::DeskObject& o) {
  cv::RNG rng(o.texture_seed + 7);
  vtkNew<vtkTransform> t;
  t->Translate(o.centre.x, o.centre.y, o.base_z + o.height_m / 2);
  t->RotateX(90.0);
  r->AddActor(cylinder(o.length_m / 2, o.height_m, 40, t,
                       {rng.uniform(0.05, 0.9), rng.uniform(0.05, 0.9), rng.uniform(0.05, 0.9)}, 0.4));
}

void addRoom(vtkRenderer* r, const sim::Scene& scene, const Shading& sh) {
  const sim::DeskLayout& d = scene.desk;
  const double dx = d.x_far - d.x_near, dy = d.y_left - d.y_right;
  cv::Mat top = vtk_tex::deskTop(texels(dy, dx, kDeskTexel), scene.seed);
  bakeShadows(&top, {d.x_far, d.y_left, d.top_z}, {0, -dy, 0}, {-dx, 0, 0}, -1, sh);
  r->AddActor(quad({d.x_far, d.y_left, d.top_z}, {0, -dy, 0}, {-dx, 0, 0}, top, 0.08, 12));
  const double H = 0.72;
  const cv::Mat side(8, 64, CV_8UC3, cv::Scalar(0.18 * 255, 0.22 * 255, 0.28 * 255));
  r->AddActor(quad({d.x_near, d.y_left, d.top_z}, {0, -dy, 0}, {0, 0, -H}, side));
  r->AddActor(quad({d.x_far, d.y_left, d.top_z}, {-dx, 0, 0}, {0, 0, -H}, side));
  r->AddActor(quad({d.x_near, d.y_right, d.top_z}, {dx, 0, 0}, {0, 0, -H}, side));
  const double fz = d.top_z - H;
  r->AddActor(quad({d.x_far + 1.5, d.y_left + 2, fz}, {0, -(dy + 4), 0}, {-(dx + 3), 0, 0},
                   vtk_tex::floorTexture(cv::Size(400, 400), scene.seed)));
  // The wall 1.5 m behind the desk's far edge, light plaster.
  const cv::Mat wall(16, 16, CV_8UC3, cv::Scalar(0.55 * 255, 0.6 * 255, 0.62 * 255));
  r->AddActor(quad({d.x_far + 1.5, d.y_left + 2, fz + 2.6}, {0, -(dy + 4), 0}, {0, 0, -2.6}, wall));
  if (d.draw_marker) {
    const double paper = 1.25 * d.marker_size_m;
    // Upright as seen from the robot: texture top towards +X, its left towards +Y.
    r->AddActor(quad({d.marker_centre.x + paper / 2, d.marker_centre.y + paper / 2, d.top_z + 0.0002},
                     {0, -paper, 0}, {-paper, 0, 0}, vtk_tex::marker(d.marker_id, 400), 0.02, 5));
  }
}

vtkSmartPointer<vtkLight> spot(const cv::Vec3d& at, const cv::Vec3d& target, double on_target) {
  auto l = vtkSmartPointer<vtkLight>::New();
  l->SetLightTypeToSceneLight();
  l->SetPositional(true);
  l->SetPosition(at[0], at[1], at[2]);
  l->SetFocalPoint(target[0], target[1], target[2]);
  l->SetConeAngle(60);
  l->SetExponent(1);
  l->SetAttenuationValues(0, 0, 1);  // 1 / d^2
  const double d2 = cv::norm(at - target) * cv::norm(at - target);
  l->SetIntensity(on_target * d2);
  l->SetColor(1, 1, 1);
  return l;
}

}  // namespace

void VtkRenderOptions::check() const {
  auto bad = [](const std::string& m) { throw Error(ErrorCode::kBadArgument, "VTK desk: " + m); };
  if (!(lux > 0 && lux <= 5000)) bad("lux must be in (0, 5000]");
  if (!(reference_lux > 0)) bad("reference_lux must be > 0");
  if (!(daylight_fraction >= 0 && daylight_fraction <= 1)) bad("daylight_fraction must be in [0, 1]");
  if (!(full_well_e >= 100) || !(read_noise_e >= 0)) bad("bad sensor noise");
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 5)) bad("blur_sigma_px must be in [0, 5]");
  if (jpeg_quality < 0 || jpeg_quality > 100) bad("jpeg_quality must be in [0, 100]");
}

struct VtkDeskRenderer::Impl {
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  Impl() {
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(8);
    window->AddRenderer(renderer);
    renderer->AutomaticLightCreationOff();
    renderer->SetBackground(0.05, 0.05, 0.05);
  }

  // Linear light (BGR, float, 1 = full scale at the reference light) seen through one camera.
  cv::Mat view(const cv::Matx34d& P, cv::Size size) {
    const camera::CameraPose pose = camera::StereoCalibration::decompose(P);
    const cv::Matx33d& K = pose.K;
    if (std::abs(K(0, 0) - K(1, 1)) > 1e-3 * K(0, 0) || std::abs(K(0, 1)) > 1e-6 * K(0, 0))
      throw Error(ErrorCode::kBadArgument, "VTK desk: needs square pixels without skew");
    const cv::Matx33d Rt = pose.R.t();
    const cv::Vec3d C = -(Rt * pose.t);
    const cv::Vec3d axis = Rt * cv::Vec3d(0, 0, 1), up = -(Rt * cv::Vec3d(0, 1, 0));
    vtkCamera* cam = renderer->GetActiveCamera();
    cam->SetPosition(C[0], C[1], C[2]);
    cam->SetFocalPoint(C[0] + axis[0], C[1] + axis[1], C[2] + axis[2]);
    cam->SetViewUp(up[0], up[1], up[2]);
    cam->SetViewAngle(2.0 * std::atan(0.5 * size.height / K(1, 1)) * 180.0 / CV_PI);
    // The principal point (OpenCV: pixel centres at integers; VTK: at half-integers, y up), from
    // vtkCamera's frustum, whose axis lands at -WindowCenter in normalised device coordinates.
    // The rig's principal point is the image centre, where both terms vanish (checked by the
    // test on the marker's corners); an off-centre one is untested.
    cam->SetWindowCenter(1.0 - 2.0 * (K(0, 2) + 0.5) / size.width,
                         2.0 * (K(1, 2) + 0.5) / size.height - 1.0);
    cam->SetClippingRange(0.05, 8.0);
    window->SetSize(size.width, size.height);
    window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkImageData* img = grab->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    if (dims[0] != size.width || dims[1] != size.height)
      throw Error(ErrorCode::kDevice, "VTK desk: the render window gave another size");
    const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
    cv::Mat rgb(size, CV_8UC3);
    for (int y = 0; y < size.height; ++y)
      std::copy_n(src + 3 * (size.height - 1 - y) * size.width, 3 * size.width, rgb.ptr<unsigned char>(y));
    cv::Mat bgr, f;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    bgr.convertTo(f, CV_32FC3, 1.0 / 255.0);
    return f;
  }
};

VtkDeskRenderer::VtkDeskRenderer() : impl_(std::make_unique<Impl>()) {}
VtkDeskRenderer::~VtkDeskRenderer() = default;

namespace {

// The sensor: exposure fixed at the reference light, optics blur, shot and read noise, an
// RGGB mosaic demosaiced by OpenCV, gamma 1/2.2, 8 bits, optionally JPEG.
cv::Mat sensor(const cv::Mat& linear, const VtkRenderOptions& o, cv::RNG& rng) {
  const double gain = kWhiteLevel / (kWhitePage * (kAmbient + kDirect)) * o.lux / o.reference_lux;
  cv::Mat lin = linear * gain;
  if (o.blur_sigma_px > 0) cv::GaussianBlur(lin, lin, {0, 0}, o.blur_sigma_px);
  cv::Mat out(lin.size(), CV_8UC3);
  cv::Mat raw(lin.size(), CV_8UC1);
  auto encode = [&](float v) {
    const double e = std::max(0.0, double(v)) * o.full_well_e;
    const double s = std::sqrt(e + o.read_noise_e * o.read_noise_e);
    const double n = std::clamp((e + rng.gaussian(s)) / o.full_well_e, 0.0, 1.0);
    return cv::saturate_cast<uchar>(255.0 * std::pow(n, 1.0 / 2.2));
  };
  for (int y = 0; y < lin.rows; ++y) {
    const cv::Vec3f* p = lin.ptr<cv::Vec3f>(y);
    uchar* r = raw.ptr<uchar>(y);
    cv::Vec3b* q = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < lin.cols; ++x) {
      if (o.bayer) {
        // RGGB: R at (even, even), B at (odd, odd), G elsewhere (BGR channel 2, 0, 1).
        const int ch = (y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0);
        r[x] = encode(p[x][ch]);
      } else {
        q[x] = cv::Vec3b(encode(p[x][0]), encode(p[x][1]), encode(p[x][2]));
      }
    }
  }
  if (o.bayer) cv::demosaicing(raw, out, cv::COLOR_BayerBG2BGR);
  if (o.jpeg_quality > 0) {
    std::vector<uchar> buf;
    cv::imencode(".jpg", out, buf, {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality});
    out = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  return out;
}

}  // namespace

VtkStereoRender VtkDeskRenderer::render(const sim::Scene& scene, const sim::RigOptions& rig,
                                        const VtkRenderOptions& options, uint64_t noise_seed) {
  options.check();
  rig.check();
  if (rig.k1 != 0.0) throw Error(ErrorCode::kBadArgument, "VTK desk: pinhole rigs only (k1 = 0)");
  vtkRenderer* r = impl_->renderer;
  r->RemoveAllViewProps();
  r->RemoveAllLights();
  const sim::DeskLayout& d = scene.desk;
  const cv::Vec3d centre(0.5 * (d.x_near + d.x_far), 0.5 * (d.y_left + d.y_right), d.top_z);
  const double day = options.daylight_fraction;
  // An overhead lamp a little to the user's right, and a window far to the left (+Y), low.
  Shading sh;
  sh.on = options.shadows;
  if (day < 1) sh.lamps.push_back({centre + cv::Vec3d(-0.1, -0.25, 1.6), 1 - day});
  if (day > 0) sh.lamps.push_back({centre + cv::Vec3d(0.3, 2.6, 1.3), day});
  for (const Lamp& l : sh.lamps) r->AddLight(spot(l.position, centre, kDirect * l.share));
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].kind != sim::ObjectKind::kSheet)
      sh.casters.push_back({static_cast<int>(i), boxPoints(scene.objects[i])});
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const sim::DeskObject& o = scene.objects[i];
    const int k = static_cast<int>(i);
    switch (o.kind) {
      case sim::ObjectKind::kBook: addBook(r, o, k, scene.seed, sh); break;
      case sim::ObjectKind::kSheet: addSheet(r, o, k, sh); break;
      case sim::ObjectKind::kPen: addPen(r, o); break;
      case sim::ObjectKind::kMug: addMug(r, o); break;
    }
  }
  addRoom(r, scene, sh);

  VtkStereoRender out;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  cv::RNG rng(noise_seed * 6364136223846793005ull + 1442695040888963407ull);
  out.left = sensor(impl_->view(calib.P_L, rig.image_size), options, rng);
  out.right = sensor(impl_->view(calib.P_R, rig.image_size), options, rng);

  // The ground truth depends on the geometry only: the simulator's, for the same scene.
  sim::Illumination light;
  light.lux = options.lux;
  light.daylight_fraction = options.daylight_fraction;
  sim::CameraSettings cs;
  cs.supersampling = 1;
  out.truth = sim::renderStereo(scene, rig, light, cs, noise_seed).truth;
  return out;
}

}  // namespace rovis::testing
