// The mechanism view's animation: the slider at a recorded step shows the trajectory's
// configuration at that time; play, pause and step; traces; the trajectory chart's cursor;
// the frame sequence; a trajectory.h5 read as the CSV is.
#include <gtest/gtest.h>

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QLineSeries>
#include <QMenu>
#include <QMouseEvent>
#include <QSlider>
#include <QTabWidget>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "animation_controller.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/output/trajectory_hdf5.h"
#include "gesim/output/trajectory_recorder.h"
#include "main_window.h"
#include "mechanism_painter.h"
#include "mechanism_panel.h"
#include "mechanism_view.h"
#include "results_browser.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

// The slider-crank solved step by step, as a run records it; written to `csv` when given.
output::TrajectoryTable SliderCrankRun(const model::Model& m, const QString& csv = {}) {
  const auto system = kinematics::System::Compile(m);
  kinematics::Simulation sim(system);
  output::TrajectoryRecorder recorder(system, sim.step_count());
  EXPECT_TRUE(sim.Initialise().ok());
  recorder.Record(sim);
  for (int k = 0; k < sim.step_count(); ++k) {
    EXPECT_TRUE(sim.Step().ok());
    recorder.Record(sim);
  }
  if (!csv.isEmpty()) {
    QDir().mkpath(QFileInfo(csv).absolutePath());
    recorder.WriteCsv(csv.toStdString());
  }
  return recorder.ToTable();
}

int PointIndex(const model::Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (m.points[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

TEST(Animation, TheSliderAtTShowsTheConfigurationAtT) {
  EnsureApplication();
  // The default slider-crank: a crank of 0.1 turning at one revolution per second from the x
  // axis, so B(t) = 0.1 (cos 2 pi t, sin 2 pi t); tIncr 1 ms.
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  MechanismPanel panel;
  panel.resize(640, 520);
  panel.ShowModel(m, true);
  panel.SetTrajectory(SliderCrankRun(m));
  panel.show();
  QApplication::processEvents();  // the layout gives the view its size
  MechanismView* view = panel.view();
  Camera camera;
  camera.SetView(StandardView::kTop);
  camera.target = {0.0, 0.0, 0.0};
  camera.scale = 1000.0;  // (x, y) at pixel (w / 2 + 1000 x, h / 2 - 1000 y)
  view->SetCamera(camera);
  const int cx = view->width() / 2, cy = view->height() / 2;
  ASSERT_GT(cy, 110);

  panel.time_slider()->setValue(250);  // t = 0.25: B = (0, 0.1)
  EXPECT_NEAR(panel.animation()->time(), 0.25, 1e-12);
  const int b = PointIndex(m, "B");
  ASSERT_GE(b, 0);
  EXPECT_NEAR(view->positions().points[b][0], 0.0, 1e-9);
  EXPECT_NEAR(view->positions().points[b][1], 0.1, 1e-9);
  const QImage shot = view->grab().toImage();
  int crank = -1;
  for (std::size_t g = 0; g < m.groups.size(); ++g) {
    if (m.groups[g].name == "crank") crank = static_cast<int>(g);
  }
  ASSERT_GE(crank, 0);
  EXPECT_EQ(shot.pixelColor(cx, cy - 100).rgb(), GroupColour(crank).rgb());
  // Where B was at t = 0, (0.1, 0), there is no point now.
  EXPECT_NE(shot.pixelColor(cx + 100, cy).rgb(), GroupColour(crank).rgb());

  // Stepping moves one recorded step; the slider follows the time.
  panel.animation()->StepForward();
  EXPECT_NEAR(panel.animation()->time(), 0.251, 1e-12);
  EXPECT_EQ(panel.time_slider()->value(), 251);
  panel.animation()->StepBack();
  panel.animation()->StepBack();
  EXPECT_EQ(panel.time_slider()->value(), 249);
  const double angle = 2 * std::numbers::pi * 0.249;
  EXPECT_NEAR(view->positions().points[b][0], 0.1 * std::cos(angle), 1e-9);
  EXPECT_NEAR(view->positions().points[b][1], 0.1 * std::sin(angle), 1e-9);
}

TEST(Animation, PlayAdvancesTheTimeAndStopsAtTheEnd) {
  EnsureApplication();
  AnimationController clock;
  clock.SetTimes({0.0, 0.1, 0.2, 0.3});
  clock.SetSpeed(4.0);  // the span in 75 ms of wall time
  clock.Play();
  EXPECT_TRUE(clock.playing());
  QElapsedTimer wall;
  wall.start();
  while (clock.playing() && wall.elapsed() < 5000) QApplication::processEvents();
  EXPECT_FALSE(clock.playing());
  EXPECT_EQ(clock.time(), 0.3);
  EXPECT_EQ(clock.row(), 3);
  clock.Play();  // from the start again
  EXPECT_TRUE(clock.playing());
  clock.Pause();
  EXPECT_FALSE(clock.playing());
  EXPECT_LT(clock.time(), 0.3);
}

TEST(Animation, ATraceIsTheCouplerCurve) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  MechanismPanel panel;
  panel.ShowModel(m, true);
  const output::TrajectoryTable table = SliderCrankRun(m);
  panel.SetTrajectory(table);
  panel.SetTraced("B", true);
  // The crank pin's path: every recorded step, on the circle of radius 0.1 about A.
  ASSERT_EQ(panel.view()->traces().size(), 1u);
  const auto& path = panel.view()->traces().front();
  ASSERT_EQ(path.size(), table.rows());
  for (const model::Vec3& p : path) EXPECT_NEAR(std::hypot(p[0], p[1]), 0.1, 1e-9);
  EXPECT_NEAR(path[500][0], -0.1, 1e-9);  // half a turn at t = 0.5
  panel.SetTraced("B", false);
  EXPECT_TRUE(panel.traced().empty());
  EXPECT_TRUE(panel.view()->traces().empty());
}

// How far `colour` is from the trace's colour (the largest channel difference).
int TraceDistance(QColor colour) {
  return std::max({std::abs(colour.red() - kTraceColour.red()),
                   std::abs(colour.green() - kTraceColour.green()),
                   std::abs(colour.blue() - kTraceColour.blue())});
}

// Distance from `p` to the polyline through `line`, in pixels.
double DistanceToPolyline(QPointF p, const std::vector<QPointF>& line) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const QPointF a = line[i], ab = line[i + 1] - a;
    const double len2 = QPointF::dotProduct(ab, ab);
    const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    const QPointF d = p - (a + t * ab);
    best = std::min(best, std::hypot(d.x(), d.y()));
  }
  return best;
}

TEST(Animation, ATracePickedFromTheListFollowsTheProjectedTrajectory) {
  EnsureApplication();
  // The four-bar's rocker pin C swings on an arc about D; its path is drawn from the
  // trajectory's q:C.x, q:C.y columns.
  const model::Model m = mechanisms::MakeMechanism("four-bar");
  MechanismPanel panel;
  panel.resize(640, 520);
  panel.ShowModel(m, true);
  const output::TrajectoryTable table = SliderCrankRun(m);
  panel.SetTrajectory(table);
  panel.show();
  QApplication::processEvents();
  // The list offers the unknown points only, and picking C traces it.
  EXPECT_EQ(panel.TraceablePoints(), (QStringList{"B", "C"}));
  panel.FillTraceMenu();
  auto* pick = panel.trace_menu()->findChild<QAction*>("trace:C");
  ASSERT_NE(pick, nullptr);
  EXPECT_FALSE(pick->isChecked());
  pick->setChecked(true);
  EXPECT_EQ(panel.traced(), (std::set<std::string>{"C"}));
  panel.FillTraceMenu();
  pick = panel.trace_menu()->findChild<QAction*>("trace:C");
  ASSERT_NE(pick, nullptr);
  EXPECT_TRUE(pick->isChecked());

  MechanismView* view = panel.view();
  panel.time_slider()->setValue(0);
  const QImage shot = view->Render(view->size());
  const Camera& camera = view->camera();
  const int cx = table.Find("q:C.x"), cy = table.Find("q:C.y");
  ASSERT_GE(cx, 0);
  ASSERT_GE(cy, 0);
  std::vector<QPointF> projected;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const Projected p = camera.Project({table.columns[cx][r], table.columns[cy][r], 0.0});
    projected.emplace_back(p.x, p.y);
  }
  // At several times away from the mechanism drawn at t = 0, the trace's colour is at the
  // projected position (within a pixel: the line is antialiased).
  int checked = 0;
  for (std::size_t r = 0; r < table.rows(); r += 50) {
    const QPointF at = projected[r];
    if (!view->ElementAt(at).isEmpty()) continue;  // under a link or a point of the frame
    int nearest = 255;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = static_cast<int>(std::lround(at.x())) + dx;
        const int y = static_cast<int>(std::lround(at.y())) + dy;
        nearest = std::min(nearest, TraceDistance(shot.pixelColor(x, y)));
      }
    }
    EXPECT_LT(nearest, 60) << "row " << r << " at " << at.x() << "," << at.y();
    ++checked;
  }
  EXPECT_GE(checked, 10);
  // And every pixel of the trace's colour lies on that projected path.
  int trace_pixels = 0;
  for (int y = 0; y < shot.height(); ++y) {
    for (int x = 0; x < shot.width(); ++x) {
      if (TraceDistance(shot.pixelColor(x, y)) >= 40) continue;
      ++trace_pixels;
      EXPECT_LT(DistanceToPolyline(QPointF(x + 0.5, y + 0.5), projected), 2.0) << x << "," << y;
    }
  }
  EXPECT_GT(trace_pixels, 50);

  // A right click on B (no drag) offers Trace B in the view's context menu.
  QString offered;
  panel.set_menu_runner([&](QMenu* menu, QPoint) -> QAction* {
    for (QAction* a : menu->actions()) offered += a->text() + ";";
    QAction* b = menu->findChild<QAction*>("trace:B");
    if (b != nullptr) b->trigger();
    return b;
  });
  const QPoint at = view->PixelOf("B").toPoint();
  const QPointF global = view->mapToGlobal(QPointF(at));
  QMouseEvent press(QEvent::MouseButtonPress, QPointF(at), global, Qt::RightButton, Qt::RightButton,
                    Qt::NoModifier);
  QApplication::sendEvent(view, &press);
  QMouseEvent release(QEvent::MouseButtonRelease, QPointF(at), global, Qt::RightButton,
                      Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(view, &release);
  EXPECT_EQ(offered, "Trace B;Trace none;");
  EXPECT_EQ(panel.traced(), (std::set<std::string>{"B", "C"}));
  EXPECT_EQ(view->traces().size(), 2u);
  // On a fixed point there is nothing to trace, only Trace none.
  offered.clear();
  EXPECT_TRUE(panel.ShowContextMenu("A", QPoint()));
  EXPECT_EQ(offered, "Trace none;");

  // Trace none clears the list.
  panel.FillTraceMenu();
  auto* none = panel.trace_menu()->findChild<QAction*>("trace:none");
  ASSERT_NE(none, nullptr);
  none->trigger();
  EXPECT_TRUE(panel.traced().empty());
  EXPECT_TRUE(view->traces().empty());
}

TEST(Animation, TheChartCursorFollowsTheTimeAndAClickOnTheChartMovesIt) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  const QString csv = TempPath("animated-run/trajectory.csv");
  SliderCrankRun(m, csv);
  MainWindow window;
  window.document()->Reset(m, true);
  window.ShowResults(QString(), QFileInfo(csv).absolutePath());
  ResultsBrowser* browser = window.results_browser();
  MechanismPanel* panel = window.mechanism();
  ASSERT_EQ(panel->trajectory().rows(), 1001u);
  browser->tabs()->setCurrentIndex(browser->tabs()->count() - 1);  // the trajectory chart
  window.show();
  QApplication::processEvents();

  panel->time_slider()->setValue(400);
  ASSERT_TRUE(browser->trajectory_cursor().has_value());
  EXPECT_NEAR(*browser->trajectory_cursor(), 0.4, 1e-12);
  QChart* chart = browser->trajectory_chart();
  ASSERT_TRUE(browser->CursorX().has_value());
  EXPECT_NEAR(*browser->CursorX(), chart->mapToPosition(QPointF(0.4, 0.0)).x(), 1e-6);

  // A click on the chart at t = 0.7 moves the animation there.
  const QPointF in_chart(chart->mapToPosition(QPointF(0.7, 0.0)).x(),
                         chart->plotArea().center().y());
  const QPoint pixel = browser->trajectory_view()->mapFromScene(chart->mapToScene(in_chart));
  ASSERT_TRUE(browser->ClickTrajectoryChart(pixel));
  EXPECT_NEAR(panel->animation()->time(), 0.7, 2e-3);  // within a pixel's worth of time
  EXPECT_NEAR(*browser->trajectory_cursor(), panel->animation()->time(), 1e-12);
}

// A run that wrote trajectory.h5 is charted and animated as one that wrote trajectory.csv: the
// same numbers reach the chart and the view.
TEST(Animation, ATrajectoryH5IsChartedAndAnimatedLikeTheCsv) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  const output::TrajectoryTable table = SliderCrankRun(m);
  const QString h5 = TempPath("hdf5-run/trajectory.h5");
  QDir(TempPath("hdf5-run")).removeRecursively();
  QDir().mkpath(QFileInfo(h5).absolutePath());
  {
    output::Hdf5TrajectoryWriter writer(h5.toStdString());
    output::TrajectoryHeader header;
    header.names = table.names;
    writer.Begin(header);
    std::vector<double> row(table.names.size());
    for (std::size_t r = 0; r < table.rows(); ++r) {
      for (std::size_t c = 0; c < row.size(); ++c) row[c] = table.columns[c][r];
      writer.Append(row);
    }
    writer.Commit("{}");
  }
  MainWindow window;
  window.document()->Reset(m, true);
  window.ShowResults(QString(), QFileInfo(h5).absolutePath());
  ASSERT_EQ(window.mechanism()->trajectory().rows(), table.rows());
  EXPECT_EQ(window.mechanism()->trajectory().columns, table.columns);
  ResultsBrowser* browser = window.results_browser();
  EXPECT_EQ(browser->trajectory_column_names().size(),
            static_cast<qsizetype>(table.names.size() - 1));
  auto* line = qobject_cast<QLineSeries*>(browser->trajectory_chart()->series().value(0));
  ASSERT_NE(line, nullptr);
  ASSERT_EQ(line->count(), static_cast<int>(table.rows()));
  EXPECT_EQ(line->at(500).y(), table.columns[1][500]);

  // Opened from the panel's button, under any name.
  const QString renamed = TempPath("hdf5-run/run.bin");
  QFile::remove(renamed);
  ASSERT_TRUE(QFile::rename(h5, renamed));
  MechanismPanel panel;
  panel.ShowModel(m, true);
  QString error;
  ASSERT_TRUE(panel.LoadTrajectory(renamed, &error)) << error.toStdString();
  EXPECT_EQ(panel.trajectory().columns, table.columns);
}

TEST(Animation, TheFrameSequenceHasOneImageOfTheRequestedSizePerFrame) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  MechanismPanel panel;
  panel.ShowModel(m, true);
  QString error;
  const QString folder = TempPath("frames");
  QDir().mkpath(folder);
  EXPECT_FALSE(panel.ExportFrames(folder, QSize(64, 48), 4, &error));  // no trajectory yet
  EXPECT_TRUE(error.contains("no trajectory")) << error.toStdString();
  panel.SetTrajectory(SliderCrankRun(m));
  panel.animation()->SetTime(0.3);
  ASSERT_TRUE(panel.ExportFrames(folder, QSize(64, 48), 4, &error)) << error.toStdString();
  for (int f = 0; f < 4; ++f) {
    const QImage frame(
        QDir(folder).filePath(QStringLiteral("frame_%1.png").arg(f, 4, 10, QChar('0'))));
    EXPECT_EQ(frame.size(), QSize(64, 48)) << f;
  }
  EXPECT_FALSE(QFileInfo::exists(QDir(folder).filePath("frame_0004.png")));
  EXPECT_NEAR(panel.animation()->time(), 0.3, 1e-12);  // the view is back where it was
  EXPECT_FALSE(panel.ExportFrames(TempPath("no-such-folder"), QSize(64, 48), 2, &error));

  // The disk fills after 100 bytes: the first frame fails, and no half of it is left.
  const QString full_folder = TempPath("frames-full-disk");
  QDir().mkpath(full_folder);
  {
    const FileSizeLimit full(100);
    EXPECT_FALSE(panel.ExportFrames(full_folder, QSize(320, 240), 3, &error));
  }
  EXPECT_TRUE(error.contains("frame_0000.png")) << error.toStdString();
  EXPECT_EQ(FolderEntries(full_folder), QStringList()) << error.toStdString();
}

}  // namespace
}  // namespace gesim::studio
