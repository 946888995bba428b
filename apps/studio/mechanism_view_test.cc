// The mechanism view: what it draws where (a known point at the pixel its camera puts it, in
// its group's colour), what a click selects, and how it follows the document.
#include "mechanism_view.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QMouseEvent>
#include <QPainter>
#include <cmath>
#include <numbers>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_reader.h"
#include "graph_view.h"
#include "group_tree.h"
#include "main_window.h"
#include "mechanism_painter.h"
#include "mechanism_panel.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

int GroupIndex(const model::Model& m, const std::string& group) {
  for (std::size_t g = 0; g < m.groups.size(); ++g) {
    if (m.groups[g].name == group) return static_cast<int>(g);
  }
  return -1;
}

// The stewart platform seen from the top, centred on the origin, 100 pixels per unit, in a
// 600 x 400 view: a point (x, y, z) lands at pixel (300 + 100 x, 200 - 100 y).
void ShowFromTheTop(MechanismView* view, const model::Model& m) {
  view->resize(600, 400);
  view->ShowModel(m, true);
  Camera camera;
  camera.SetView(StandardView::kTop);
  camera.target = {0.0, 0.0, 0.0};
  camera.scale = 100.0;
  view->SetCamera(camera);
}

void Click(QWidget* widget, QPoint at) {
  const QPointF global = widget->mapToGlobal(QPointF(at));
  QMouseEvent press(QEvent::MouseButtonPress, QPointF(at), global, Qt::LeftButton, Qt::LeftButton,
                    Qt::NoModifier);
  QApplication::sendEvent(widget, &press);
  QMouseEvent release(QEvent::MouseButtonRelease, QPointF(at), global, Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(widget, &release);
}

// Two groups one behind the other along y: the link L1-L2 (group near, y = -1) crosses the
// point P (group far, y = +1) in the front and the back view; Q1 (near) hides Q2 (far).
const char* kTwoDepths = R"(gesim: 1
name: two-depths
dimension: 3
points:
  - {name: P, at: [0, 1, 0]}
  - {name: L1, at: [-1, -1, 0]}
  - {name: L2, at: [1, -1, 0]}
  - {name: Q1, at: [0.5, -1, 0.5]}
  - {name: Q2, at: [0.5, 1, 0.5]}
constraints:
  - {name: link, kind: distance, points: [L1, L2], length: 2}
groups:
  - {name: near, unknowns: [L1, L2, Q1], equations: [link]}
  - {name: far, unknowns: [P, Q2], equations: []}
)";

// The scene drawn with the front view (looking along +y) or the back one (along -y), 100
// pixels per unit about the origin, into a 400 x 300 image.
QImage DrawTwoDepths(const model::Model& m, bool back, Camera* camera) {
  camera->SetView(StandardView::kFront);
  if (back) camera->Orbit(std::numbers::pi, 0.0);
  camera->target = {0.0, 0.0, 0.0};
  camera->scale = 100.0;
  camera->width = 400;
  camera->height = 300;
  const model::MechanismPositions positions = model::InitialPositions(m);
  QImage image(camera->width, camera->height, QImage::Format_ARGB32);
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing, true);
  PaintOptions options;
  options.arrow_length = ArrowLength(positions);
  PaintMechanism(&painter, BuildScene(m), positions, *camera, options);
  return image;
}

TEST(MechanismView, TheNearerElementIsOnTopFromTheFrontAndFromTheBack) {
  EnsureApplication();
  const model::ReadResult read = model::ReadModelText(kTwoDepths);
  ASSERT_TRUE(read.ok());
  const model::Model& m = read.model;
  const QRgb near = GroupColour(GroupIndex(m, "near")).rgb();
  const QRgb far = GroupColour(GroupIndex(m, "far")).rgb();
  for (const bool back : {false, true}) {
    Camera camera;
    const QImage shot = DrawTwoDepths(m, back, &camera);
    // The viewer is at -y in the front view, at +y in the back one.
    EXPECT_NEAR(camera.Toward()[1], back ? 1.0 : -1.0, 1e-12);
    const Projected p = camera.Project({0.0, 1.0, 0.0});
    const Projected link_middle = camera.Project({0.0, -1.0, 0.0});
    ASSERT_NEAR(p.x, link_middle.x, 1e-9);  // the overlap pixel: P behind or before the link
    ASSERT_NEAR(p.y, link_middle.y, 1e-9);
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    EXPECT_EQ(shot.pixelColor(x, y).rgb(), back ? far : near) << (back ? "back" : "front");
    // Q1 and Q2 overlap: the nearer point's colour.
    const Projected q = camera.Project({0.5, -1.0, 0.5});
    const int qx = static_cast<int>(std::floor(q.x)), qy = static_cast<int>(std::floor(q.y));
    EXPECT_EQ(shot.pixelColor(qx, qy).rgb(), back ? far : near) << (back ? "back" : "front");
    // Away from the overlap both are drawn: the link left of the middle, ...
    const Projected left = camera.Project({back ? 0.5 : -0.5, -1.0, 0.0});
    EXPECT_EQ(shot.pixelColor(static_cast<int>(left.x), static_cast<int>(left.y)).rgb(), near);
  }
}

TEST(MechanismView, APointIsDrawnInItsGroupsColourAtItsPixel) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("stewart");
  MechanismView view;
  ShowFromTheTop(&view, m);
  const model::Point* b1 = m.FindPoint("B1");
  ASSERT_NE(b1, nullptr);
  const int x = static_cast<int>(std::floor(300 + 100 * b1->at[0].value));
  const int y = static_cast<int>(std::floor(200 - 100 * b1->at[1].value));
  const QImage shot = view.grab().toImage();
  ASSERT_EQ(shot.size(), QSize(600, 400));
  const int leg1 = GroupIndex(m, "leg1");
  ASSERT_GE(leg1, 0);
  EXPECT_EQ(shot.pixelColor(x, y).rgb(), GroupColour(leg1).rgb()) << x << "," << y;
  // A fixed point: the dark square of the elements without a group.
  const model::Point* a1 = m.FindPoint("A1");
  const int ax = static_cast<int>(std::floor(300 + 100 * a1->at[0].value));
  const int ay = static_cast<int>(std::floor(200 - 100 * a1->at[1].value));
  EXPECT_EQ(shot.pixelColor(ax, ay).rgb(), GroupColour(-1).rgb());
  EXPECT_NE(GroupColour(-1).rgb(), GroupColour(leg1).rgb());
  // Far from every element: the background.
  EXPECT_EQ(shot.pixelColor(5, 395).rgb(), QColor(Qt::white).rgb());
}

TEST(MechanismView, AClickOnAPointSelectsIt) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("stewart");
  MechanismView view;
  ShowFromTheTop(&view, m);
  QStringList selected;
  QObject::connect(&view, &MechanismView::ElementSelected,
                   [&](const QString& name) { selected << name; });
  const model::Point* b1 = m.FindPoint("B1");
  Click(&view, QPoint(static_cast<int>(300 + 100 * b1->at[0].value),
                      static_cast<int>(200 - 100 * b1->at[1].value)));
  ASSERT_EQ(selected.count(), 1);
  EXPECT_EQ(selected.front(), "B1");
  EXPECT_EQ(view.highlighted(), "B1");
  // Empty space selects nothing.
  Click(&view, QPoint(5, 395));
  EXPECT_EQ(selected.count(), 1);
}

TEST(MechanismView, SelectionIsSharedWithTheTreeAndTheGraph) {
  EnsureApplication();
  MainWindow window;
  window.document()->Reset(mechanisms::MakeMechanism("stewart"), true);
  MechanismView* view = window.mechanism()->view();
  window.show();
  QApplication::processEvents();
  view->SetView(StandardView::kTop);
  const QPointF at = view->PixelOf("D3");
  ASSERT_GE(at.x(), 0.0);
  Click(view, at.toPoint());
  ASSERT_TRUE(window.group_tree()->SelectedElement().has_value());
  EXPECT_EQ(window.group_tree()->SelectedElement()->name, "D3");
  EXPECT_EQ(window.graph_view()->SelectedGroup(), "leg3");
  // Selecting in the tree highlights it here.
  ASSERT_TRUE(window.group_tree()->SelectElement("B5_on_platform"));
  EXPECT_EQ(view->highlighted(), "B5_on_platform");
}

TEST(MechanismView, FollowsEditsAndUndo) {
  EnsureApplication();
  MainWindow window;
  model::Model m = mechanisms::MakeMechanism("stewart");
  window.document()->Reset(m, true);
  MechanismView* view = window.mechanism()->view();
  const std::size_t b1 = 2;
  ASSERT_EQ(m.points[b1].name, "B1");
  const model::Vec3 before = view->positions().points[b1];
  m.points[b1].at = {0.5, -0.5, 1.25};
  window.document()->Edit(m, "move B1");
  EXPECT_EQ(view->positions().points[b1], (model::Vec3{0.5, -0.5, 1.25}));
  window.document()->undo_stack()->undo();
  EXPECT_EQ(view->positions().points[b1], before);
  // A new point appears in the scene.
  m = window.document()->model();
  m.points.push_back({"E", {0.0, 0.0, 2.0}, false, {}});
  window.document()->Edit(m, "add E");
  EXPECT_EQ(view->scene().points.back().name, "E");
}

TEST(MechanismView, APlanarModelIsSeenInItsPlaneAndDoesNotOrbit) {
  EnsureApplication();
  MechanismView view;
  view.resize(400, 300);
  view.ShowModel(mechanisms::MakeMechanism("slider-crank"), true);
  EXPECT_EQ(view.scene().dimension, 2);
  EXPECT_NEAR(view.camera().Toward()[2], 1.0, 1e-12);  // looking down z
  view.SetView(StandardView::kIso);                    // refused for a planar model
  EXPECT_NEAR(view.camera().Toward()[2], 1.0, 1e-12);
  // The crank is a link, the slider's line an axis.
  bool link = false, axis = false;
  for (const auto& s : view.scene().segments) {
    link |= s.name == "crank_length" && s.style == MechanismScene::SegmentItem::Style::kLink;
    axis |= s.name == "slider_y" && s.style == MechanismScene::SegmentItem::Style::kAxis;
  }
  EXPECT_TRUE(link);
  EXPECT_TRUE(axis);
}

TEST(MechanismView, CheckShowsTheAssembledConfiguration) {
  EnsureApplication();
  MainWindow window;
  model::Model m = mechanisms::MakeMechanism("slider-crank");
  model::Point* b = nullptr;
  for (auto& p : m.points) {
    if (p.name == "B") b = &p;
  }
  ASSERT_NE(b, nullptr);
  b->at = {0.09, 0.01};  // a rough guess; at t = 0 the crank lies along x: B = (0.1, 0)
  window.document()->Reset(m, true);
  MechanismView* view = window.mechanism()->view();
  const std::size_t index = static_cast<std::size_t>(b - m.points.data());
  EXPECT_EQ(view->positions().points[index], (model::Vec3{0.09, 0.01, 0.0}));
  window.CheckAndAssemble();
  EXPECT_NEAR(view->positions().points[index][0], 0.1, 1e-12);
  EXPECT_NEAR(view->positions().points[index][1], 0.0, 1e-12);
}

TEST(MechanismView, TheWindowScreenshotShowsTheMechanism) {
  EnsureApplication();
  MainWindow window;
  const model::Model m = mechanisms::MakeMechanism("stewart");
  window.document()->Reset(m, true);
  window.show();
  QApplication::processEvents();
  MechanismView* view = window.mechanism()->view();
  view->SetView(StandardView::kTop);
  const QPoint at = view->mapTo(&window, view->PixelOf("B1").toPoint());
  const QString path = TempPath("window-with-mechanism.png");
  ASSERT_TRUE(window.SaveScreenshot(path));
  const QImage shot(path);
  ASSERT_FALSE(shot.isNull());
  EXPECT_EQ(shot.pixelColor(at).rgb(), GroupColour(GroupIndex(m, "leg1")).rgb());
}

TEST(MechanismView, AFramedViewStaysFramedWhenResizedUntilTheUserTurnsIt) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("stewart");
  MechanismView view;
  view.resize(200, 150);
  view.show();
  QApplication::processEvents();
  view.ShowModel(m, true);
  const double small = view.camera().scale;
  view.resize(800, 600);
  QApplication::processEvents();
  EXPECT_GT(view.camera().scale, 3.0 * small);
  for (const auto& p : m.points) {
    const QPointF at = view.PixelOf(QString::fromStdString(p.name));
    EXPECT_TRUE(QRectF(0, 0, 800, 600).contains(at)) << p.name;
  }
  // Once the user has moved the camera, a resize keeps it.
  Camera turned = view.camera();
  turned.Orbit(0.3, 0.1);
  view.SetCamera(turned);
  const double scale = view.camera().scale;
  view.resize(400, 300);
  QApplication::processEvents();
  EXPECT_EQ(view.camera().scale, scale);
}

TEST(MechanismView, RendersAndExportsImagesOfTheRequestedSize) {
  EnsureApplication();
  MechanismPanel panel;
  panel.resize(500, 400);
  panel.ShowModel(mechanisms::MakeMechanism("stewart"), true);
  EXPECT_EQ(panel.view()->Render(QSize(123, 45)).size(), QSize(123, 45));
  const QString path = TempPath("stewart-view.png");
  QString error;
  ASSERT_TRUE(panel.ExportPng(path, QSize(1920, 1080), &error)) << error.toStdString();
  EXPECT_EQ(QImage(path).size(), QSize(1920, 1080));
  EXPECT_FALSE(panel.ExportPng(TempPath("no/such/folder/view.png"), QSize(10, 10), &error));
  EXPECT_TRUE(error.contains("no/such/folder")) << error.toStdString();
}

TEST(MechanismView, AFailedExportLeavesNoHalfWrittenPng) {
  EnsureApplication();
  MechanismPanel panel;
  panel.resize(500, 400);
  panel.ShowModel(mechanisms::MakeMechanism("stewart"), true);
  const QString folder = TempPath("failed-export");
  ASSERT_TRUE(QDir().mkpath(folder));
  const QString path = QDir(folder).filePath("view.png");
  QString error;
  {
    // The disk fills after 200 bytes: the encoded image (kilobytes) cannot all be written.
    const FileSizeLimit full(200);
    EXPECT_FALSE(panel.ExportPng(path, QSize(640, 480), &error));
  }
  EXPECT_TRUE(error.contains(path)) << error.toStdString();
  EXPECT_EQ(FolderEntries(folder), QStringList()) << error.toStdString();

  // An earlier export stays whole when a later one fails.
  ASSERT_TRUE(panel.ExportPng(path, QSize(320, 240), &error)) << error.toStdString();
  QFile before(path);
  ASSERT_TRUE(before.open(QIODevice::ReadOnly));
  const QByteArray bytes = before.readAll();
  before.close();
  {
    const FileSizeLimit full(200);
    EXPECT_FALSE(panel.ExportPng(path, QSize(640, 480), &error));
  }
  QFile after(path);
  ASSERT_TRUE(after.open(QIODevice::ReadOnly));
  EXPECT_EQ(after.readAll(), bytes);
  EXPECT_EQ(FolderEntries(folder), QStringList{"view.png"});
  EXPECT_EQ(QImage(path).size(), QSize(320, 240));

  // A "folder" that is a file cannot take one, even for root.
  const QString plain = TempPath("plain-file");
  {
    QFile file(plain);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  }
  EXPECT_FALSE(panel.ExportPng(plain + "/view.png", QSize(10, 10), &error));
  EXPECT_TRUE(error.contains("plain-file/view.png")) << error.toStdString();

  // A read-only folder (unless the tests run as root, whom permissions do not stop).
  const QString locked = TempPath("read-only");
  ASSERT_TRUE(QDir().mkpath(locked));
  QFile::setPermissions(locked, QFile::ReadOwner | QFile::ExeOwner);
  if (::access(QFile::encodeName(locked).constData(), W_OK) != 0) {
    EXPECT_FALSE(panel.ExportPng(QDir(locked).filePath("view.png"), QSize(10, 10), &error));
    EXPECT_TRUE(error.contains("read-only/view.png")) << error.toStdString();
    EXPECT_EQ(FolderEntries(locked), QStringList());
  }
  QFile::setPermissions(locked, QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner);
}

}  // namespace
}  // namespace gesim::studio
