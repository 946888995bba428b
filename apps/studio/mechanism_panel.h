// The mechanism dock: the mechanism view (mechanism_view.h) with its buttons (fit, the standard
// views, trace and the list of traced points, export) and the animation bar (play/pause, step back
// and forward, speed, the time slider). It draws the document's model at its file's positions, at
// the assembled configuration after Check (ShowAssembled), and a run's trajectory (SetTrajectory,
// or one picked from disk) at the animation's time; every edit redraws it (ShowModel), keeping the
// trajectory when the model still matches it.
#ifndef GESIM_APPS_STUDIO_MECHANISM_PANEL_H_
#define GESIM_APPS_STUDIO_MECHANISM_PANEL_H_

#include <QPoint>
#include <QSize>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <functional>
#include <set>
#include <string>

#include "gesim/model/model.h"
#include "gesim/output/trajectory_positions.h"
#include "gesim/output/trajectory_table.h"

class QAction;
class QCheckBox;
class QComboBox;
class QLabel;
class QMenu;
class QToolButton;
class QSlider;

namespace gesim::studio {

class AnimationController;
class MechanismView;

class MechanismPanel : public QWidget {
  Q_OBJECT

 public:
  // Asked for a file name (`what`: "png", "folder", "csv"); "" cancels. Tests inject theirs.
  using PathQuestion = std::function<QString(const QString& what)>;

  explicit MechanismPanel(QWidget* parent = nullptr);
  ~MechanismPanel() override;

  MechanismView* view() { return view_; }
  AnimationController* animation() { return animation_; }
  QSlider* time_slider() { return slider_; }
  const output::TrajectoryTable& trajectory() const { return trajectory_; }

  // Redraws the model; `new_document` frames it and drops the trajectory of the one before.
  void ShowModel(const model::Model& model, bool new_document = false);
  // The assembled configuration (output::AssembledPositions); false with `error` when there is
  // none (the view keeps the file's positions).
  bool ShowAssembled(QString* error);
  // Animates a trajectory of this model (the run's trajectory.csv or trajectory.h5, told apart
  // by the content); the time goes to its start.
  void SetTrajectory(output::TrajectoryTable table);
  bool LoadTrajectory(const QString& path, QString* error);
  void ClearTrajectory();

  // Traces the path of a point through the trajectory (a coupler curve); off removes it.
  void SetTraced(const QString& point, bool on);
  const std::set<std::string>& traced() const { return traced_; }
  // The points the Traces list offers (the unknown ones: a fixed point does not move), and the
  // list itself, filled from the model and the traced points each time it opens.
  QStringList TraceablePoints() const;
  QMenu* trace_menu() { return trace_menu_; }
  void FillTraceMenu();
  // The view's context menu on `point` (a right click): Trace POINT, checked while traced, for
  // an unknown point, and Trace none. Runs the menu through the runner (QMenu::exec: it
  // triggers the action chosen and returns it, or null; the tests inject theirs); false when
  // there is nothing to offer.
  using MenuRunner = std::function<QAction*(QMenu* menu, QPoint at)>;
  bool ShowContextMenu(const QString& point, QPoint at);
  void set_menu_runner(MenuRunner run) { menu_runner_ = std::move(run); }

  // The view as a PNG of `size` pixels; the animation as `frames` PNGs (frame_0000.png, ...,
  // evenly spaced over the trajectory's span) in `folder`. False with `error` on failure.
  bool ExportPng(const QString& path, QSize size, QString* error);
  bool ExportFrames(const QString& folder, QSize size, int frames, QString* error);

  void set_path_question(PathQuestion ask) { path_question_ = std::move(ask); }

 signals:
  void TimeChanged(double t);
  void Message(const QString& text);

 private:
  void ShowTime(double t);
  void UpdateTraces();
  void UpdateBar();

  MechanismView* view_;
  AnimationController* animation_;
  QToolButton* play_;
  QSlider* slider_;
  QLabel* time_label_;
  QComboBox* speed_;
  QCheckBox* trace_;
  QToolButton* trace_button_;
  QMenu* trace_menu_;
  model::Model model_;
  output::TrajectoryTable trajectory_;
  output::TrajectoryPositionColumns columns_;
  std::set<std::string> traced_;
  PathQuestion path_question_;
  MenuRunner menu_runner_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MECHANISM_PANEL_H_
