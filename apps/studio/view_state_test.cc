#include "view_state.h"

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QFile>
#include <QGraphicsItem>
#include <QGraphicsScene>
#include <QStatusBar>

#include "gesim/model/model_writer.h"
#include "graph_view.h"
#include "main_window.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

const QString kStewartFile = QStringLiteral(GESIM_SOURCE_DIR "/models/stewart.yaml");

QByteArray Contents(const QString& path) {
  QFile file(path);
  return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

TEST(ViewState, JsonRoundTrip) {
  ViewState s;
  s.node_positions["platform"] = QPointF(12.5, -40);
  s.node_positions["leg 3"] = QPointF(0, 300);
  s.window_geometry = QByteArray("\x01\x02\x00\xff", 4);
  s.window_state = QByteArray("state");
  s.splitter_sizes["mainSplitter"] = {600, 200};
  ViewState back;
  QString error;
  ASSERT_TRUE(ViewStateFromJson(ViewStateToJson(s), &back, &error)) << error.toStdString();
  EXPECT_EQ(back.node_positions, s.node_positions);
  EXPECT_EQ(back.window_geometry, s.window_geometry);
  EXPECT_EQ(back.window_state, s.window_state);
  EXPECT_EQ(back.splitter_sizes, s.splitter_sizes);

  EXPECT_FALSE(ViewStateFromJson("{not json", &back, &error));
  EXPECT_TRUE(error.contains("not JSON")) << error.toStdString();
  EXPECT_FALSE(ViewStateFromJson(R"({"gesim-studio-view": 99})", &back, &error));
  EXPECT_FALSE(
      ViewStateFromJson(R"({"gesim-studio-view": 1, "nodes": {"a": [1]}})", &back, &error));
  EXPECT_TRUE(error.contains("'a'")) << error.toStdString();
}

TEST(ViewState, AMovedNodeIsRestoredInANewWindowAndTheModelFileStaysTheCliFile) {
  EnsureApplication();
  const QString path = TempPath("stewart-view.yaml");
  QPointF moved_centre;
  std::string model_text;
  {
    MainWindow window;
    ASSERT_TRUE(window.OpenFile(kStewartFile));
    GraphView* graph = window.graph_view();
    const QPointF before = graph->NodeCentre("leg3");
    // A drag: the item moves in the scene (what ItemIsMovable does under the mouse), and the
    // end of the drag records where it went. (A synthetic QMouseEvent would create a pointing
    // device that outlives the QApplication and crashes the test program at exit.)
    EXPECT_FALSE(graph->CommitDraggedNodes());  // nothing moved yet
    for (QGraphicsItem* item : graph->scene()->items()) {
      if (item->data(0).toString() == "leg3") item->setPos(QPointF(150, 60));
    }
    EXPECT_TRUE(graph->CommitDraggedNodes());
    QCoreApplication::processEvents();  // the redraw after the drag
    ASSERT_EQ(graph->NodePositions().count("leg3"), 1u);
    moved_centre = graph->NodeCentre("leg3");
    EXPECT_NEAR(moved_centre.x() - before.x(), 150, 1e-9);
    EXPECT_NEAR(moved_centre.y() - before.y(), 60, 1e-9);
    // A redraw after an edit keeps the moved node where the user put it.
    graph->ShowModel(window.document()->model());
    EXPECT_EQ(graph->NodeCentre("leg3"), moved_centre);

    ASSERT_TRUE(window.SaveAs(path));
    model_text = model::WriteModelText(window.document()->model());
  }
  // The model file is exactly what the library writes; the view is in the side file.
  EXPECT_EQ(Contents(path).toStdString(), model_text);
  EXPECT_TRUE(QFile::exists(ViewStatePath(path)));
  EXPECT_TRUE(Contents(ViewStatePath(path)).contains("leg3"));

  MainWindow reopened;
  ASSERT_TRUE(reopened.OpenFile(path));
  EXPECT_EQ(reopened.graph_view()->NodeCentre("leg3"), moved_centre);
  EXPECT_EQ(reopened.graph_view()->NodePositions().size(), 1u);

  // New forgets the moved nodes.
  reopened.set_close_question([](const QString&) { return QMessageBox::Discard; });
  ASSERT_TRUE(reopened.NewModel("stewart"));
  EXPECT_TRUE(reopened.graph_view()->NodePositions().empty());
}

TEST(ViewState, ACorruptViewStateIsIgnoredWithAMessage) {
  EnsureApplication();
  const QString path = TempPath("stewart-corrupt-view.yaml");
  {
    MainWindow window;
    ASSERT_TRUE(window.OpenFile(kStewartFile));
    window.graph_view()->MoveNode("leg1", QPointF(400, 400));
    ASSERT_TRUE(window.SaveAs(path));
  }
  {
    QFile side(ViewStatePath(path));
    ASSERT_TRUE(side.open(QIODevice::WriteOnly | QIODevice::Truncate));
    side.write("{\"gesim-studio-view\": 1, \"nodes\": ");  // cut short
  }
  MainWindow window;
  ASSERT_TRUE(window.OpenFile(path));
  EXPECT_TRUE(window.last_check().coherent());
  EXPECT_TRUE(window.graph_view()->NodePositions().empty());
  const QString message = window.statusBar()->currentMessage();
  EXPECT_TRUE(message.contains(ViewStatePath(path))) << message.toStdString();
  EXPECT_TRUE(message.contains("ignored")) << message.toStdString();
  // A side file that is not there is no message at all.
  QFile::remove(ViewStatePath(path));
  window.statusBar()->clearMessage();
  ASSERT_TRUE(window.OpenFile(path));
  EXPECT_TRUE(window.statusBar()->currentMessage().isEmpty());
}

}  // namespace
}  // namespace gesim::studio
