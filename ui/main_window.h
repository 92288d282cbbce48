#pragma once
// The operator's window: composes the image views, the panels, the quality surface, the 3D
// desk, the book list and the log, and wires them to the rig session and the selection. It
// computes nothing.
#include <map>

#include <QMainWindow>

#include "ui/frame_types.h"
#include "ui/image_view.h"
#include "ui/language.h"

class QAction;
class QActionGroup;
class QDockWidget;
class QLabel;
class QPlainTextEdit;
class QPushButton;

namespace rovis::ui {

class BookList;
class BookSelection;
class DeskView3D;
class FetchPanel;
class RigPanel;
class RigSession;
class SurfaceView;
class ThresholdPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  enum class Layer { kRoi, kEdges, kLines, kCandidates, kBooks };

  explicit MainWindow(RigSession* session, QWidget* parent = nullptr);
  ~MainWindow() override;

  ImageView* leftView() const { return left_; }
  ImageView* rightView() const { return right_; }
  BookList* bookList() const { return list_; }
  SurfaceView* surfaceView() const { return surface_; }
  DeskView3D* deskView() const { return desk3d_; }
  BookSelection* selection() const { return selection_; }
  ThresholdPanel* thresholdPanel() const { return thresholds_; }
  QPlainTextEdit* logView() const { return log_; }
  QAction* layerAction(Layer l) const { return layer_actions_.at(l); }
  QAction* scanningAction() const { return scanning_; }

  bool setLanguage(const QString& code);
  QString language() const { return language_.current(); }
  void setHighContrast(bool on);
  void setClosedLoop(bool on);
  bool highContrast() const;
  void saveSettings() const;
  void restoreSettings();

 signals:
  // The operator confirmed a book: the request for the arm.
  void fetchRequested(const rovis::ui::FetchRequest& request);

 protected:
  void closeEvent(QCloseEvent* e) override;
  void changeEvent(QEvent* e) override;

 private:
  void createViews();
  void createActions();
  void connectAll();
  void retranslate();
  void showFrame(const ProcessedFrame& f);
  void showSelection(int id);
  void switchPressed();  // the single switch: start scanning, then confirm
  void updateLayers();
  void updateStatus();
  void log(const QString& line);

  RigSession* session_;
  BookSelection* selection_;
  Language language_;
  ImageView *left_, *right_;
  QLabel *left_caption_, *right_caption_;
  ThresholdPanel* thresholds_;
  RigPanel* rig_;
  SurfaceView* surface_;
  DeskView3D* desk3d_;
  QPushButton* reset_view_;
  BookList* list_;
  FetchPanel* fetch_;
  QPlainTextEdit* log_;
  QDockWidget *dock_thresholds_, *dock_rig_, *dock_surface_, *dock_3d_, *dock_books_, *dock_log_;
  QLabel *status_rate_, *status_chain_, *status_dropped_, *status_marker_;
  std::map<Layer, QAction*> layer_actions_;
  QAction *next_, *previous_, *confirm_, *cancel_, *scanning_, *switch_, *high_contrast_,
      *reset_3d_, *reseed_, *closed_loop_, *quit_, *lang_en_, *lang_de_;
  QMenu *menu_view_, *menu_select_, *menu_rig_, *menu_language_;
  QActionGroup* lang_group_;
  std::string last_error_;
};

}  // namespace rovis::ui
