#include "mechanism_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QRegularExpression>
#include <QSignalBlocker>
#include <QSlider>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <exception>

#include "animation_controller.h"
#include "gesim/output/assembled_positions.h"
#include "gesim/output/trajectory_file.h"
#include "image_file.h"
#include "mechanism_view.h"

namespace gesim::studio {
namespace {

// Tool buttons, narrow: the dock shares the window's width with the work area and the graph.
QToolButton* Button(const QString& text, const char* name, const QString& tip) {
  auto* b = new QToolButton;
  b->setText(text);
  b->setObjectName(name);
  b->setToolTip(tip);
  return b;
}

// "1920x1080" (or "1920 x 1080"); an empty size when it does not read.
QSize ParseSize(const QString& text) {
  const QRegularExpression re(QStringLiteral("^\\s*(\\d+)\\s*[xX]\\s*(\\d+)\\s*$"));
  const auto m = re.match(text);
  if (!m.hasMatch()) return {};
  const int w = m.captured(1).toInt(), h = m.captured(2).toInt();
  if (w < 1 || h < 1 || w > 16384 || h > 16384) return {};
  return {w, h};
}

// Every point the trajectory records (an unknown point with all its coordinate columns).
bool Recorded(const output::TrajectoryPositionColumns& columns, int point, int dimension) {
  if (point < 0 || point >= static_cast<int>(columns.points.size())) return false;
  for (int k = 0; k < dimension; ++k) {
    if (columns.points[point][k] < 0) return false;
  }
  return true;
}

}  // namespace

MechanismPanel::MechanismPanel(QWidget* parent)
    : QWidget(parent),
      view_(new MechanismView),
      animation_(new AnimationController(this)),
      play_(Button(tr("Play"), "playButton", tr("Play the trajectory from the current time"))),
      slider_(new QSlider(Qt::Horizontal)),
      time_label_(new QLabel),
      speed_(new QComboBox),
      trace_(new QCheckBox(tr("Trace"))) {
  setObjectName("mechanismPanel");
  // A tool bar: when the dock is narrow, the buttons that do not fit go to its extension menu.
  auto* tools = new QToolBar;
  tools->setObjectName("mechanismTools");
  auto* fit = Button(tr("Fit"), "fitButton", tr("Frame the whole mechanism"));
  connect(fit, &QToolButton::clicked, view_, &MechanismView::FitView);
  tools->addWidget(fit);
  const std::pair<const char*, StandardView> views[] = {{"Front", StandardView::kFront},
                                                        {"Top", StandardView::kTop},
                                                        {"Side", StandardView::kSide},
                                                        {"Iso", StandardView::kIso}};
  for (const auto& [label, which] : views) {
    auto* b = Button(tr(label), label, tr("Look along the axes: %1 view").arg(tr(label)));
    connect(b, &QToolButton::clicked, this, [this, which] { view_->SetView(which); });
    tools->addWidget(b);
  }
  trace_->setObjectName("traceBox");
  trace_->setToolTip(tr("Trace the path of the selected point through the trajectory"));
  connect(trace_, &QCheckBox::toggled, this, [this](bool on) {
    if (!on) {
      traced_.clear();
      UpdateTraces();
    } else if (!view_->highlighted().isEmpty()) {
      SetTraced(view_->highlighted(), true);
    }
  });
  connect(view_, &MechanismView::ElementSelected, this, [this](const QString& name) {
    if (trace_->isChecked()) SetTraced(name, true);
  });
  tools->addWidget(trace_);
  // The points to trace, picked from a list: every unknown point of the model, checked while
  // traced (several at once: a coupler curve and the crank's circle).
  trace_button_ =
      Button(tr("Traces"), "tracesButton", tr("Choose the points whose paths are drawn"));
  trace_menu_ = new QMenu(trace_button_);
  trace_menu_->setObjectName("tracesMenu");
  trace_button_->setMenu(trace_menu_);
  trace_button_->setPopupMode(QToolButton::InstantPopup);
  connect(trace_menu_, &QMenu::aboutToShow, this, &MechanismPanel::FillTraceMenu);
  tools->addWidget(trace_button_);
  connect(view_, &MechanismView::ContextRequested, this, &MechanismPanel::ShowContextMenu);
  menu_runner_ = [](QMenu* menu, QPoint at) { return menu->exec(at); };
  auto* spacer = new QWidget;
  spacer->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
  tools->addWidget(spacer);
  auto* open =
      Button(tr("Trajectory\u2026"), "openTrajectoryButton",
             tr("Animate a trajectory (trajectory.csv or trajectory.h5) written by gesim run"));
  connect(open, &QToolButton::clicked, this, [this] {
    const QString path = path_question_(QStringLiteral("csv"));
    QString error;
    if (!path.isEmpty() && !LoadTrajectory(path, &error)) emit Message(error);
  });
  tools->addWidget(open);
  auto* png = Button(tr("PNG\u2026"), "exportPngButton", tr("Save the view as a PNG"));
  auto ask_size = [this](QSize* size) {
    bool ok = false;
    const QString text = QInputDialog::getText(
        this, tr("Image size"), tr("Width x height in pixels:"), QLineEdit::Normal,
        QStringLiteral("%1x%2").arg(2 * view_->width()).arg(2 * view_->height()), &ok);
    if (!ok) return false;
    *size = ParseSize(text);
    if (size->isEmpty()) {
      emit Message(tr("Image size: \"%1\" does not read as WIDTHxHEIGHT (1 to 16384 each), "
                      "e.g. 1920x1080")
                       .arg(text));
      return false;
    }
    return true;
  };
  connect(png, &QToolButton::clicked, this, [this, ask_size] {
    const QString path = path_question_(QStringLiteral("png"));
    QSize size;
    QString error;
    if (path.isEmpty() || !ask_size(&size)) return;
    if (!ExportPng(path, size, &error)) emit Message(error);
  });
  tools->addWidget(png);
  auto* frames = Button(tr("Frames\u2026"), "exportFramesButton",
                        tr("Save the animation as a PNG frame sequence in a folder"));
  connect(frames, &QToolButton::clicked, this, [this, ask_size] {
    const QString folder = path_question_(QStringLiteral("folder"));
    QSize size;
    QString error;
    if (folder.isEmpty() || !ask_size(&size)) return;
    if (!ExportFrames(folder, size, static_cast<int>(trajectory_.rows()), &error)) {
      emit Message(error);
    }
  });
  tools->addWidget(frames);

  auto* bar = new QHBoxLayout;
  auto* back = Button(tr("\u25c0|"), "stepBackButton", tr("The previous recorded step"));
  auto* forward = Button(tr("|\u25b6"), "stepForwardButton", tr("The next recorded step"));
  connect(back, &QToolButton::clicked, animation_, &AnimationController::StepBack);
  connect(forward, &QToolButton::clicked, animation_, &AnimationController::StepForward);
  connect(play_, &QToolButton::clicked, this, [this] {
    if (animation_->playing()) {
      animation_->Pause();
    } else {
      animation_->Play();
    }
  });
  connect(animation_, &AnimationController::PlayingChanged, this,
          [this](bool playing) { play_->setText(playing ? tr("Pause") : tr("Play")); });
  speed_->setObjectName("speedBox");
  speed_->setToolTip(tr("Model seconds per second"));
  for (double s : {0.1, 0.25, 0.5, 1.0, 2.0, 4.0}) speed_->addItem(tr("%1x").arg(s), s);
  speed_->setCurrentIndex(3);
  connect(speed_, &QComboBox::currentIndexChanged, this,
          [this] { animation_->SetSpeed(speed_->currentData().toDouble()); });
  slider_->setObjectName("timeSlider");
  slider_->setToolTip(tr("The recorded time step shown"));
  connect(slider_, &QSlider::valueChanged, animation_, &AnimationController::SetRow);
  connect(animation_, &AnimationController::TimeChanged, this, &MechanismPanel::ShowTime);
  time_label_->setObjectName("timeLabel");
  time_label_->setMinimumWidth(70);
  bar->addWidget(play_);
  bar->addWidget(back);
  bar->addWidget(forward);
  bar->addWidget(speed_);
  bar->addWidget(slider_, 1);
  bar->addWidget(time_label_);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(tools);
  layout->addWidget(view_, 1);
  layout->addLayout(bar);

  path_question_ = [this](const QString& what) {
    if (what == QLatin1String("folder")) {
      return QFileDialog::getExistingDirectory(this, tr("Folder for the frames"));
    }
    if (what == QLatin1String("csv")) {
      return QFileDialog::getOpenFileName(this, tr("Open trajectory"), QString(),
                                          tr("trajectories (*.csv *.h5 *.hdf5);;all files (*)"));
    }
    return QFileDialog::getSaveFileName(this, tr("Save view"), QString(), tr("PNG (*.png)"));
  };
  UpdateBar();
}

MechanismPanel::~MechanismPanel() = default;

void MechanismPanel::ShowModel(const model::Model& model, bool new_document) {
  model_ = model;
  if (new_document) {
    trajectory_ = {};
    traced_.clear();
  }
  view_->ShowModel(model_, new_document);
  columns_ = output::FindPositionColumns(model_, trajectory_);
  if (trajectory_.rows() > 0) ShowTime(animation_->time());
  UpdateTraces();
  UpdateBar();
}

bool MechanismPanel::ShowAssembled(QString* error) {
  std::string why;
  const auto positions = output::AssembledPositions(model_, &why);
  if (!positions) {
    if (error) *error = tr("Mechanism view: %1").arg(QString::fromStdString(why));
    return false;
  }
  view_->SetPositions(*positions);
  return true;
}

void MechanismPanel::SetTrajectory(output::TrajectoryTable table) {
  trajectory_ = std::move(table);
  columns_ = output::FindPositionColumns(model_, trajectory_);
  std::vector<double> times;
  if (columns_.time >= 0) times = trajectory_.columns[static_cast<std::size_t>(columns_.time)];
  UpdateBar();
  animation_->SetTimes(std::move(times));
  ShowTime(animation_->time());
  UpdateTraces();
}

bool MechanismPanel::LoadTrajectory(const QString& path, QString* error) {
  try {
    SetTrajectory(output::ReadTrajectory(path.toStdString()));  // CSV or HDF5
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  emit Message(tr("Animating %1: %2 recorded steps").arg(path).arg(trajectory_.rows()));
  return true;
}

void MechanismPanel::ClearTrajectory() { SetTrajectory({}); }

void MechanismPanel::SetTraced(const QString& point, bool on) {
  if (on) {
    traced_.insert(point.toStdString());
  } else {
    traced_.erase(point.toStdString());
  }
  UpdateTraces();
}

QStringList MechanismPanel::TraceablePoints() const {
  QStringList names;
  for (const model::Point& p : model_.points) {
    if (!p.fixed) names << QString::fromStdString(p.name);
  }
  return names;
}

void MechanismPanel::FillTraceMenu() {
  trace_menu_->clear();
  const QStringList names = TraceablePoints();
  for (const QString& name : names) {
    QAction* action = trace_menu_->addAction(name);
    action->setObjectName(QStringLiteral("trace:") + name);
    action->setCheckable(true);
    action->setChecked(traced_.count(name.toStdString()) != 0);
    connect(action, &QAction::toggled, this, [this, name](bool on) { SetTraced(name, on); });
  }
  if (names.isEmpty()) trace_menu_->addAction(tr("(no unknown points)"))->setEnabled(false);
  if (!traced_.empty()) {
    trace_menu_->addSeparator();
    QAction* none = trace_menu_->addAction(tr("Trace none"));
    none->setObjectName("trace:none");
    connect(none, &QAction::triggered, this, [this] {
      traced_.clear();
      UpdateTraces();
    });
  }
}

bool MechanismPanel::ShowContextMenu(const QString& point, QPoint at) {
  QMenu menu(this);
  menu.setObjectName("mechanismContextMenu");
  if (TraceablePoints().contains(point)) {
    QAction* trace = menu.addAction(tr("Trace %1").arg(point));
    trace->setObjectName(QStringLiteral("trace:") + point);
    trace->setCheckable(true);
    trace->setChecked(traced_.count(point.toStdString()) != 0);
    connect(trace, &QAction::toggled, this, [this, point](bool on) { SetTraced(point, on); });
  }
  if (!traced_.empty()) {
    QAction* none = menu.addAction(tr("Trace none"));
    none->setObjectName("trace:none");
    connect(none, &QAction::triggered, this, [this] {
      traced_.clear();
      UpdateTraces();
    });
  }
  if (menu.actions().isEmpty()) return false;
  menu_runner_(&menu, at);  // as QMenu::exec: the chosen action is triggered
  return true;
}

void MechanismPanel::UpdateTraces() {
  std::vector<std::vector<model::Vec3>> traces;
  const std::size_t rows = trajectory_.rows();
  for (std::size_t i = 0; i < model_.points.size() && rows > 0; ++i) {
    if (traced_.count(model_.points[i].name) == 0) continue;
    if (!Recorded(columns_, static_cast<int>(i), model_.dimension)) continue;
    std::vector<model::Vec3> path(rows, model::Vec3{0.0, 0.0, 0.0});
    for (int k = 0; k < model_.dimension; ++k) {
      const std::vector<double>& c = trajectory_.columns[columns_.points[i][k]];
      for (std::size_t r = 0; r < rows; ++r) path[r][k] = c[r];
    }
    traces.push_back(std::move(path));
  }
  view_->SetTraces(std::move(traces));
}

void MechanismPanel::UpdateBar() {
  const int rows = static_cast<int>(trajectory_.rows());
  const bool has = rows > 0 && columns_.time >= 0;
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, std::max(0, rows - 1));
  }
  for (QWidget* w : std::initializer_list<QWidget*>{play_, slider_, speed_}) w->setEnabled(has);
  if (!has) time_label_->setText(tr("no trajectory"));
}

void MechanismPanel::ShowTime(double t) {
  if (trajectory_.rows() == 0 || columns_.time < 0) {
    view_->SetPositions(model::InitialPositions(model_));
    return;
  }
  view_->SetPositions(output::PositionsAtTime(model_, trajectory_, columns_, t));
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(animation_->row());
  }
  time_label_->setText(tr("t = %1 s").arg(t, 0, 'f', 4));
  emit TimeChanged(t);
}

bool MechanismPanel::ExportPng(const QString& path, QSize size, QString* error) {
  if (size.isEmpty()) {
    if (error) *error = tr("Export: the image size must be at least 1 x 1 pixel");
    return false;
  }
  // Encoded in memory, then written whole or not at all: a failed write leaves no half a PNG.
  QString why;
  if (!SavePngAtomically(view_->Render(size), path, &why)) {
    if (error) *error = tr("Export: %1").arg(why);  // names the file and why
    return false;
  }
  emit Message(tr("Saved %1 (%2 x %3)").arg(path).arg(size.width()).arg(size.height()));
  return true;
}

bool MechanismPanel::ExportFrames(const QString& folder, QSize size, int frames, QString* error) {
  if (trajectory_.rows() == 0 || animation_->empty()) {
    if (error)
      *error =
          tr("Export frames: no trajectory to animate (run the model, or open a "
             "trajectory.csv)");
    return false;
  }
  if (size.isEmpty() || frames < 1) {
    if (error) *error = tr("Export frames: give at least one frame of at least 1 x 1 pixel");
    return false;
  }
  const QDir dir(folder);
  if (!dir.exists()) {
    if (error) *error = tr("Export frames: the folder %1 does not exist").arg(folder);
    return false;
  }
  const double t0 = animation_->start(), t1 = animation_->end();
  const double now = animation_->time();
  bool ok = true;
  for (int f = 0; f < frames && ok; ++f) {
    const double t = frames == 1 ? t0 : t0 + (t1 - t0) * f / (frames - 1);
    view_->SetPositions(output::PositionsAtTime(model_, trajectory_, columns_, t));
    const QString path = dir.filePath(QStringLiteral("frame_%1.png").arg(f, 4, 10, QChar('0')));
    QString why;
    if (!SavePngAtomically(view_->Render(size), path, &why)) {
      if (error) *error = tr("Export frames: %1").arg(why);
      ok = false;
    }
  }
  ShowTime(now);
  if (ok) emit Message(tr("Saved %1 frames in %2").arg(frames).arg(folder));
  return ok;
}

}  // namespace gesim::studio
