#include "ui/desk_view_3d.h"

#include <cmath>

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkAssembly.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkCubeSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkOpenGLState.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>

namespace rovis::ui {
namespace {

void setDefaultFormatImpl() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 2);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setRedBufferSize(8);
  f.setGreenBufferSize(8);
  f.setBlueBufferSize(8);
  f.setAlphaBufferSize(8);
  f.setDepthBufferSize(24);
  f.setStencilBufferSize(8);
  f.setSamples(0);
  QSurfaceFormat::setDefaultFormat(f);
}

vtkSmartPointer<vtkMatrix4x4> pose(const cv::Matx33d& R, const cv::Vec3d& t) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, R(r, c));
    m->SetElement(r, 3, t[r]);
  }
  return m;
}

vtkSmartPointer<vtkActor> box(double lx, double ly, double lz, const cv::Vec3d& colour) {
  vtkNew<vtkCubeSource> s;
  s->SetXLength(lx);
  s->SetYLength(ly);
  s->SetZLength(lz);
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputConnection(s->GetOutputPort());
  auto a = vtkSmartPointer<vtkActor>::New();
  a->SetMapper(m);
  a->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
  return a;
}

// Three arrows (x red, y green, z blue) of the given length, in the frame's coordinates.
vtkSmartPointer<vtkAssembly> axes(double length) {
  auto a = vtkSmartPointer<vtkAssembly>::New();
  const cv::Matx33d rot[3] = {cv::Matx33d::eye(), {0, -1, 0, 1, 0, 0, 0, 0, 1},
                              {0, 0, -1, 0, 1, 0, 1, 0, 0}};  // arrow +x -> x, y, z
  const cv::Vec3d colour[3] = {{0.9, 0.1, 0.1}, {0.1, 0.8, 0.1}, {0.15, 0.3, 1.0}};
  for (int i = 0; i < 3; ++i) {
    vtkNew<vtkArrowSource> s;
    s->SetShaftRadius(0.04);
    s->SetTipRadius(0.1);
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputConnection(s->GetOutputPort());
    vtkNew<vtkActor> arrow;
    arrow->SetMapper(m);
    arrow->GetProperty()->SetColor(colour[i][0], colour[i][1], colour[i][2]);
    arrow->SetUserMatrix(pose(rot[i] * length, {0, 0, 0}));
    arrow->PickableOff();
    a->AddPart(arrow);
  }
  return a;
}

cv::Vec3d centreOf(const cv::Matx34d& P, cv::Matx33d* M_inv) {
  const cv::Matx33d M(P(0, 0), P(0, 1), P(0, 2), P(1, 0), P(1, 1), P(1, 2), P(2, 0), P(2, 1), P(2, 2));
  *M_inv = M.inv();
  return -(*M_inv * cv::Vec3d(P(0, 3), P(1, 3), P(2, 3)));
}

// Camera centres, and the left camera's frustum down to the desk plane or 1.5 m: the measured
// plane when there is one, else the simulator's desk top z = 0.
vtkSmartPointer<vtkAssembly> rigProp(const camera::StereoCalibration& c,
                                     const std::optional<stereo::Plane>& desk) {
  auto rig = vtkSmartPointer<vtkAssembly>::New();
  cv::Matx33d Minv_L, Minv_R;
  const cv::Vec3d CL = centreOf(c.P_L, &Minv_L), CR = centreOf(c.P_R, &Minv_R);
  for (const cv::Vec3d& C : {CL, CR}) {
    auto cam = box(0.05, 0.05, 0.05, {0.2, 0.2, 0.25});
    cam->SetPosition(C[0], C[1], C[2]);
    cam->PickableOff();
    rig->AddPart(cam);
  }
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  pts->InsertNextPoint(CL[0], CL[1], CL[2]);
  const double w = c.image_size.width, h = c.image_size.height;
  const cv::Vec3d px[4] = {{0, 0, 1}, {w, 0, 1}, {w, h, 1}, {0, h, 1}};
  for (const auto& p : px) {
    cv::Vec3d d = Minv_L * p;
    d /= cv::norm(d);
    // P (C + t d) = t p: positive t is in front of the camera.
    double t = 1.5;
    const stereo::Plane plane = desk.value_or(stereo::Plane{{0, 0, 1}, 0});
    const double along = plane.n.dot(d);
    if (std::abs(along) > 1e-6) {
      const double hit = (plane.d - plane.n.dot(CL)) / along;
      if (hit > 0) t = std::min(t, hit);
    }
    const cv::Vec3d X = CL + t * d;
    pts->InsertNextPoint(X[0], X[1], X[2]);
  }
  for (int i = 1; i <= 4; ++i) {
    const vtkIdType ray[2] = {0, i};
    lines->InsertNextCell(2, ray);
    const vtkIdType edge[2] = {i, i % 4 + 1};
    lines->InsertNextCell(2, edge);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputData(poly);
  vtkNew<vtkActor> frustum;
  frustum->SetMapper(m);
  frustum->GetProperty()->SetColor(1.0, 0.85, 0.1);
  frustum->GetProperty()->SetLineWidth(2);
  frustum->PickableOff();
  rig->AddPart(frustum);
  rig->PickableOff();
  return rig;
}

}  // namespace

void setDefaultSurfaceFormat() { setDefaultFormatImpl(); }

DeskView3D::DeskView3D(QWidget* parent) : QOpenGLWidget(parent) {
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  style_ = vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New();
  picker_ = vtkSmartPointer<vtkCellPicker>::New();
  picker_->SetTolerance(0.002);
  window_->SetReadyForRendering(false);
  window_->SetFrameBlitModeToNoBlit();
  window_->AddRenderer(renderer_);
  renderer_->SetBackground(0.16, 0.18, 0.22);
  renderer_->SetBackground2(0.45, 0.5, 0.58);
  renderer_->GradientBackgroundOn();
  interactor_->SetRenderWindow(window_);
  interactor_->SetInteractorStyle(style_);
  interactor_->EnableRenderOff();  // renders happen in paintGL only
  interactor_->AddObserver(vtkCommand::RenderEvent, this, &DeskView3D::onFrame);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &DeskView3D::onMakeCurrent);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &DeskView3D::onIsCurrent);
  window_->AddObserver(vtkCommand::WindowFrameEvent, this, &DeskView3D::onFrame);
  // The world frame: the robot base (the simulated rig's and a hand-eye calibrated rig's).
  world_axes_ = axes(0.25);
  renderer_->AddActor(world_axes_);
  setFocusPolicy(Qt::NoFocus);
  setDesk(sim::DeskLayout{});
  resetView();
}

DeskView3D::~DeskView3D() {
  makeCurrent();
  window_->Finalize();  // releases VTK's GL resources while the context exists
  doneCurrent();
}

void DeskView3D::onMakeCurrent(vtkObject*, unsigned long, void*) {
  if (context()) context()->makeCurrent(context()->surface());
}

void DeskView3D::onIsCurrent(vtkObject*, unsigned long, void* call_data) {
  *static_cast<bool*>(call_data) = context() && QOpenGLContext::currentContext() == context();
}

void DeskView3D::onFrame(vtkObject*, unsigned long, void*) {
  if (!in_paint_) update();
}

void DeskView3D::initializeGL() {
  window_->SetOwnContext(false);
  window_->SetReadyForRendering(true);
  window_->OpenGLInitContext();
  const double dpr = devicePixelRatioF();
  window_->SetSize(static_cast<int>(width() * dpr), static_cast<int>(height() * dpr));
  interactor_->SetSize(window_->GetSize());
  interactor_->Initialize();
  initialized_ = true;
}

void DeskView3D::resizeGL(int w, int h) {
  const double dpr = devicePixelRatioF();
  window_->SetSize(static_cast<int>(w * dpr), static_cast<int>(h * dpr));
  interactor_->SetSize(window_->GetSize());
}

void DeskView3D::paintGL() {
  if (!initialized_) return;
  in_paint_ = true;
  vtkOpenGLState* state = window_->GetState();
  state->Reset();  // Qt used the context in between: VTK's cached state is stale
  state->Push();
  window_->Render();
  ++renders_;
  QOpenGLExtraFunctions* f = context()->extraFunctions();
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  const int* s = window_->GetSize();
  window_->BlitDisplayFramebuffer(0, 0, 0, s[0], s[1], 0, 0, s[0], s[1], GL_COLOR_BUFFER_BIT,
                                  GL_NEAREST);
  // VTK's alpha channel is not opaque everywhere; the widget must be.
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0, 0, 0, 1);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->Pop();
  state->Reset();
  in_paint_ = false;
}

void DeskView3D::setDesk(const sim::DeskLayout& d) {
  if (desk_) renderer_->RemoveViewProp(desk_);
  auto a = vtkSmartPointer<vtkAssembly>::New();
  const double thick = 0.03;
  auto top = box(d.x_far - d.x_near, d.y_left - d.y_right, thick, {0.72, 0.55, 0.36});
  top->SetPosition(0.5 * (d.x_near + d.x_far), 0.5 * (d.y_left + d.y_right), d.top_z - thick / 2);
  top->PickableOff();
  a->AddPart(top);
  const double paper = d.marker_size_m * 1.25;
  auto white = box(paper, paper, 0.001, {0.97, 0.97, 0.97});
  white->SetPosition(d.marker_centre.x, d.marker_centre.y, d.top_z + 0.0005);
  white->PickableOff();
  a->AddPart(white);
  auto black = box(d.marker_size_m, d.marker_size_m, 0.001, {0.02, 0.02, 0.02});
  black->SetPosition(d.marker_centre.x, d.marker_centre.y, d.top_z + 0.0012);
  black->PickableOff();
  a->AddPart(black);
  a->PickableOff();
  desk_ = a;
  renderer_->AddViewProp(desk_);
  update();
}

void DeskView3D::setRig(const camera::StereoCalibration& calib) {
  if (cv::norm(cv::Mat(calib.P_L), cv::Mat(rig_calib_.P_L)) < 1e-6) return;  // unchanged
  rig_calib_ = calib;
  world_from_left_ = camera::StereoCalibration::worldFromCamera(calib.P_L);
  // A world that is the left camera's frame has its origin in the camera: small axes there, not
  // the robot base's quarter-metre arrows in front of the view.
  world_axes_->SetScale(camera::StereoCalibration::isCameraFrame(calib.P_L) ? 0.25 : 1.0);
  rebuildRig();
}

void DeskView3D::rebuildRig() {
  if (rig_) renderer_->RemoveViewProp(rig_);
  rig_ = rigProp(rig_calib_, use_measured_ ? measured_plane_ : std::nullopt);
  renderer_->AddViewProp(rig_);
  update();
}

void DeskView3D::setBooks(const std::vector<TrackedBook>& books) {
  // Rebuild only when something moved by more than a millimetre (noise alone does not).
  bool same = books.size() == books_.size();
  for (size_t i = 0; same && i < books.size(); ++i)
    same = books[i].id == books_[i].id &&
           cv::norm(books[i].book.frame.origin - books_[i].book.frame.origin) < 1e-3 &&
           std::abs(books[i].book.frame.psi_deg - books_[i].book.frame.psi_deg) < 0.3;
  if (same) return;
  books_ = books;
  rebuildBooks();
}

void DeskView3D::setSelected(int id) {
  if (id == selected_) return;
  selected_ = id;
  rebuildBooks();
}

void DeskView3D::setHighContrast(bool on) {
  high_contrast_ = on;
  renderer_->SetBackground(on ? 0.0 : 0.16, on ? 0.0 : 0.18, on ? 0.0 : 0.22);
  renderer_->SetGradientBackground(!on);
  rebuildBooks();
}

void DeskView3D::rebuildBooks() {
  for (auto& [id, prop] : book_props_) renderer_->RemoveViewProp(prop);
  for (auto& l : labels_) renderer_->RemoveViewProp(l);
  labels_.clear();
  book_props_.clear();
  book_of_actor_.clear();
  for (const TrackedBook& b : books_) {
    const ObjectFrame& f = b.book.frame;
    const double thick = std::clamp(b.book.height_above_desk_m.value_or(0.03), 0.008, 0.2);
    const bool sel = b.id == selected_;
    const cv::Vec3d colour = sel ? cv::Vec3d(1.0, 0.9, 0.0)
                                 : (high_contrast_ ? cv::Vec3d(1, 1, 1) : cv::Vec3d(0.35, 0.65, 0.95));
    auto assembly = vtkSmartPointer<vtkAssembly>::New();
    // The object frame: x along P2P3 (height_m), y along P1P2 (width_m), z up; origin on top.
    auto body = box(std::max(0.01, f.height_m), std::max(0.01, f.width_m), thick, colour);
    body->SetPosition(0, 0, -thick / 2);
    if (!sel) body->GetProperty()->SetOpacity(0.85);
    assembly->AddPart(body);
    book_of_actor_[body.Get()] = b.id;
    assembly->AddPart(axes(sel ? 0.12 : 0.08));
    assembly->SetUserMatrix(pose(f.R, f.origin));
    renderer_->AddViewProp(assembly);
    book_props_[b.id] = assembly;
    vtkNew<vtkBillboardTextActor3D> text;
    text->SetInput(std::to_string(b.id).c_str());
    text->SetPosition(f.origin[0], f.origin[1], f.origin[2] + 0.03);
    text->GetTextProperty()->SetFontSize(sel ? 30 : 22);
    text->GetTextProperty()->SetBold(true);
    text->GetTextProperty()->SetColor(1.0, 1.0, sel ? 0.0 : 1.0);
    text->PickableOff();
    renderer_->AddViewProp(text);
    labels_.push_back(text.Get());
  }
  update();
}

void DeskView3D::resetView() {
  vtkCamera* c = renderer_->GetActiveCamera();
  if (use_measured_ && measured_plane_ && !rig_calib_.image_size.empty()) {
    // The measured desk: from behind the left camera and a little to its right, its normal up.
    const cv::Matx44d& T = world_from_left_;
    const cv::Vec3d C(T(0, 3), T(1, 3), T(2, 3)), right(T(0, 0), T(1, 0), T(2, 0));
    const cv::Vec3d back = C - measured_centre_;
    const cv::Vec3d eye = measured_centre_ + 1.3 * back + 0.35 * cv::norm(back) * right +
                          0.15 * cv::norm(back) * measured_plane_->n;
    const cv::Vec3d& up = measured_plane_->n;
    c->SetFocalPoint(measured_centre_[0], measured_centre_[1], measured_centre_[2]);
    c->SetPosition(eye[0], eye[1], eye[2]);
    c->SetViewUp(up[0], up[1], up[2]);
    c->OrthogonalizeViewUp();
    c->SetViewAngle(35);
    renderer_->ResetCameraClippingRange();
    update();
    return;
  }
  // From behind the robot's right shoulder, the desk filling the view.
  c->SetFocalPoint(0.62, 0.0, 0.1);
  c->SetPosition(-0.35, -0.75, 1.25);
  c->SetViewUp(0, 0, 1);
  c->SetViewAngle(35);
  renderer_->ResetCameraClippingRange();
  update();
}

cv::Vec3d DeskView3D::viewUp() const {
  double u[3];
  renderer_->GetActiveCamera()->GetViewUp(u);
  return {u[0], u[1], u[2]};
}

void DeskView3D::useMeasuredDesk(bool on) {
  use_measured_ = on;
  if (desk_) desk_->SetVisibility(!on);
  if (measured_desk_) measured_desk_->SetVisibility(on);
  update();
}

void DeskView3D::setMeasuredDesk(const pipeline::StereoResult& r) {
  if (!use_measured_ || !r.desk_plane || rig_calib_.image_size.empty()) return;
  const cv::Matx44d& T = world_from_left_;
  const cv::Vec3d C(T(0, 3), T(1, 3), T(2, 3)), forward(T(0, 2), T(1, 2), T(2, 2));
  stereo::Plane plane = *r.desk_plane;
  const double nn = cv::norm(plane.n);
  if (!(nn > 0)) return;
  plane.n /= nn;
  plane.d /= nn;
  if (plane.signedDistance(C) < 0) {  // normal towards the rig: "up" for a desk it looks down on
    plane.n = -plane.n;
    plane.d = -plane.d;
  }
  // The outline: the stereo desk's region, else a 0.9 x 0.6 m plate under the books (or where
  // the left camera's axis meets the plane), its long side across the view.
  std::vector<cv::Vec3d> outline;
  cv::Vec3d centre;
  if (r.stereo_desk && r.stereo_desk->polygon.size() >= 3) {
    const roi::StereoDesk& sd = *r.stereo_desk;
    for (const auto& q : sd.polygon) outline.push_back(sd.origin + q.x * sd.e1 + q.y * sd.e2);
    centre = sd.origin;
  } else {
    if (!r.books.empty()) {
      centre = cv::Vec3d(0, 0, 0);
      for (const auto& b : r.books) centre += b.frame.origin / static_cast<double>(r.books.size());
    } else {
      const double along = plane.n.dot(forward);
      if (std::abs(along) < 1e-6) return;
      centre = C + (plane.d - plane.n.dot(C)) / along * forward;
    }
    centre -= plane.signedDistance(centre) * plane.n;
    cv::Vec3d e1 = forward - forward.dot(plane.n) * plane.n;
    if (cv::norm(e1) < 1e-6) e1 = cv::Vec3d(T(0, 0), T(1, 0), T(2, 0));
    e1 /= cv::norm(e1);
    const cv::Vec3d e2 = plane.n.cross(e1);
    for (const auto& [a, b] : {std::pair{-0.3, -0.45}, {0.3, -0.45}, {0.3, 0.45}, {-0.3, 0.45}})
      outline.push_back(centre + a * e1 + b * e2);
  }
  // Unchanged within the measurement's noise: keep the props (and the user's view).
  const bool first = !measured_plane_;
  if (measured_plane_ && plane.n.dot(measured_plane_->n) > std::cos(0.5 * CV_PI / 180) &&
      std::abs(plane.d - measured_plane_->d) < 0.003 && cv::norm(centre - measured_centre_) < 0.03 &&
      outline.size() == measured_outline_size_)
    return;
  const bool turned = measured_plane_ && plane.n.dot(measured_plane_->n) < std::cos(10 * CV_PI / 180);
  measured_plane_ = plane;
  measured_centre_ = centre;
  measured_outline_size_ = outline.size();
  if (measured_desk_) renderer_->RemoveViewProp(measured_desk_);
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> poly;
  std::vector<vtkIdType> ids;
  for (const auto& X : outline) {
    // A hair below the plane, so that the books' bottoms are not hidden in it.
    const cv::Vec3d Y = X - 0.001 * plane.n;
    ids.push_back(pts->InsertNextPoint(Y[0], Y[1], Y[2]));
  }
  poly->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->SetPolys(poly);
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputData(pd);
  auto a = vtkSmartPointer<vtkActor>::New();
  a->SetMapper(m);
  a->GetProperty()->SetColor(0.72, 0.55, 0.36);
  a->GetProperty()->SetOpacity(0.9);
  a->PickableOff();
  measured_desk_ = a;
  renderer_->AddViewProp(measured_desk_);
  if (rig_) rebuildRig();  // the frustum ends on the new plane
  if (first || turned) resetView();
  update();
}

void DeskView3D::setEventPosition(const QPointF& p, Qt::KeyboardModifiers m) {
  const double dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(p.x() * dpr), static_cast<int>(p.y() * dpr),
                                        (m & Qt::ControlModifier) ? 1 : 0,
                                        (m & Qt::ShiftModifier) ? 1 : 0);
}

void DeskView3D::mousePressEvent(QMouseEvent* e) {
  press_ = e->position();
  dragged_ = false;
  setEventPosition(e->position(), e->modifiers());
  switch (e->button()) {
    case Qt::LeftButton: interactor_->InvokeEvent(vtkCommand::LeftButtonPressEvent); break;
    case Qt::MiddleButton: interactor_->InvokeEvent(vtkCommand::MiddleButtonPressEvent); break;
    case Qt::RightButton: interactor_->InvokeEvent(vtkCommand::RightButtonPressEvent); break;
    default: break;
  }
  update();
}

void DeskView3D::mouseMoveEvent(QMouseEvent* e) {
  if ((e->position() - press_).manhattanLength() > 4) dragged_ = true;
  setEventPosition(e->position(), e->modifiers());
  interactor_->InvokeEvent(vtkCommand::MouseMoveEvent);
  update();
}

void DeskView3D::mouseReleaseEvent(QMouseEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  switch (e->button()) {
    case Qt::LeftButton: interactor_->InvokeEvent(vtkCommand::LeftButtonReleaseEvent); break;
    case Qt::MiddleButton: interactor_->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent); break;
    case Qt::RightButton: interactor_->InvokeEvent(vtkCommand::RightButtonReleaseEvent); break;
    default: break;
  }
  if (e->button() == Qt::LeftButton && !dragged_) {
    const int* pos = interactor_->GetEventPosition();
    if (picker_->Pick(pos[0], pos[1], 0, renderer_)) {
      auto it = book_of_actor_.find(picker_->GetActor());
      if (it != book_of_actor_.end()) emit bookClicked(it->second);
    }
  }
  update();
}

void DeskView3D::wheelEvent(QWheelEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  interactor_->InvokeEvent(e->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent
                                                   : vtkCommand::MouseWheelBackwardEvent);
  update();
}

}  // namespace rovis::ui
