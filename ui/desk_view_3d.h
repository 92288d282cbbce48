#pragma once
// The desk in 3D (VTK inside a QOpenGLWidget: Debian's VTK Qt module is built against Qt5, so the
// widget hosts a vtkGenericOpenGLRenderWindow itself; see CONVENTIONS.md): the desk and its
// marker, each reconstructed book as a box at its pose with its frame axes and id, the stereo
// rig with its viewing frustum, the robot base frame. Mouse: left rotate, middle (or shift+left)
// pan, wheel or right zoom; a click on a book selects it.
#include <map>
#include <optional>
#include <vector>

#include <QOpenGLWidget>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "camera/stereo_calibration.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"
#include "ui/book_tracker.h"

class vtkActor;
class vtkAssembly;
class vtkCellPicker;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkInteractorStyleTrackballCamera;
class vtkObject;
class vtkProp;
class vtkProp3D;
class vtkRenderer;

namespace rovis::ui {

// OpenGL 3.2 core, what VTK needs; call before the QApplication is created.
void setDefaultSurfaceFormat();

class DeskView3D : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit DeskView3D(QWidget* parent = nullptr);
  ~DeskView3D() override;

  void setDesk(const sim::DeskLayout& desk);
  // A rig whose desk is not the simulator's layout (a recording, a live camera): draw the desk
  // the chain measured instead (the stereo desk's region, or a plate on the marker's plane under
  // the books), end the frustum on it, and take its normal as the view's "up". The world may be
  // the left camera's frame, as a chessboard calibration gives it, where Z is the optical axis.
  void useMeasuredDesk(bool on);
  void setMeasuredDesk(const pipeline::StereoResult& result);
  bool hasMeasuredDesk() const { return measured_plane_.has_value(); }
  std::optional<stereo::Plane> measuredDesk() const { return measured_plane_; }
  cv::Vec3d viewUp() const;     // the 3D camera's, for tests
  void setRig(const camera::StereoCalibration& calib);
  void setBooks(const std::vector<TrackedBook>& books);
  void setSelected(int id);
  void setHighContrast(bool on);
  int renders() const { return renders_; }
  int bookActors() const { return static_cast<int>(book_props_.size()); }
  QSize sizeHint() const override { return {480, 360}; }

 public slots:
  void resetView();

 signals:
  void bookClicked(int id);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  void onMakeCurrent(vtkObject*, unsigned long, void*);
  void onIsCurrent(vtkObject*, unsigned long, void* call_data);
  void onFrame(vtkObject*, unsigned long, void*);
  void setEventPosition(const QPointF& p, Qt::KeyboardModifiers m);
  void rebuildBooks();
  void rebuildRig();  // the rig's prop, its frustum ending on the measured desk if in use

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkInteractorStyleTrackballCamera> style_;
  vtkSmartPointer<vtkCellPicker> picker_;
  vtkSmartPointer<vtkProp3D> desk_, rig_, measured_desk_, world_axes_;
  camera::StereoCalibration rig_calib_;
  cv::Matx44d world_from_left_ = cv::Matx44d::eye();  // of rig_calib_
  bool use_measured_ = false;
  std::optional<stereo::Plane> measured_plane_;  // normal towards the rig
  cv::Vec3d measured_centre_;
  size_t measured_outline_size_ = 0;
  std::map<int, vtkSmartPointer<vtkAssembly>> book_props_;
  std::map<vtkActor*, int> book_of_actor_;
  std::vector<vtkSmartPointer<vtkProp>> labels_;
  std::vector<TrackedBook> books_;
  int selected_ = -1;
  bool high_contrast_ = false;
  bool in_paint_ = false;
  bool initialized_ = false;
  int renders_ = 0;
  QPointF press_;
  bool dragged_ = false;
};

}  // namespace rovis::ui
