#include "main_window.h"

#include <gtest/gtest.h>

#include <QAction>
#include <QFile>
#include <QGraphicsItem>
#include <QGraphicsScene>
#include <QLineEdit>
#include <QSpinBox>
#include <algorithm>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"
#include "gesim/synthetic/synthetic_system.h"
#include "graph_view.h"
#include "group_tree.h"
#include "messages_panel.h"
#include "new_model.h"
#include "scripts_form.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

const QString kStewartFile = QStringLiteral(GESIM_SOURCE_DIR "/models/stewart.yaml");

// The 1-based line of `needle` in `text`; 0 when absent.
int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST(MainWindow, ACoherentModelCanBeExecuted) {
  EnsureApplication();
  MainWindow window;
  ASSERT_TRUE(window.OpenFile(kStewartFile));
  EXPECT_TRUE(window.last_check().coherent());
  EXPECT_EQ(window.messages()->MessageCount(), 0);
  EXPECT_TRUE(window.execute_action()->isEnabled());
  EXPECT_EQ(window.graph_view()->NodeCount(), 7);
  // The platform is drawn above its legs (solved first).
  EXPECT_LT(window.graph_view()->NodeCentre("platform").y(),
            window.graph_view()->NodeCentre("leg3").y());
}

TEST(MainWindow, AnInjectedCycleIsShownWithItsLineAndExecuteStaysDisabled) {
  EnsureApplication();
  model::Model m = mechanisms::MakeMechanism("stewart");
  model::Connection back;
  back.from = "leg1";
  back.to = "platform";
  m.connections.push_back(back);
  const std::string text = model::WriteModelText(m);
  const int line = LineOf(text, "{from: leg1, to: platform}");
  ASSERT_GT(line, 0) << text;
  const QString path = TempPath("stewart-cycle.yaml");
  {
    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(text.c_str());
  }

  MainWindow window;
  ASSERT_TRUE(window.OpenFile(path));
  EXPECT_FALSE(window.last_check().coherent());
  EXPECT_FALSE(window.execute_action()->isEnabled());
  MessagesPanel* panel = window.messages();
  int row = -1;
  for (int i = 0; i < panel->MessageCount(); ++i) {
    if (panel->topLevelItem(i)->text(MessagesPanel::kMessage).contains("cycle")) row = i;
  }
  ASSERT_GE(row, 0) << "no cycle among " << panel->MessageCount() << " messages";
  EXPECT_EQ(panel->topLevelItem(row)->text(MessagesPanel::kLine), QString::number(line));
  EXPECT_EQ(panel->topLevelItem(row)->text(MessagesPanel::kSeverity), "error");

  // Clicking the message selects the group at fault in the work area and the graph view.
  panel->Activate(row);
  EXPECT_EQ(window.group_tree()->SelectedGroup(), "platform");
  EXPECT_EQ(window.graph_view()->SelectedGroup(), "platform");

  // Removing the connection again (an edit) makes the model coherent and executable.
  model::Model fixed = window.document()->model();
  fixed.connections.pop_back();
  window.document()->Edit(fixed, "remove the connection");
  EXPECT_TRUE(window.last_check().coherent());
  EXPECT_TRUE(window.execute_action()->isEnabled());
}

TEST(MainWindow, ANonSquareGroupIsShownWithItsLine) {
  EnsureApplication();
  model::Model m = mechanisms::MakeMechanism("stewart");
  for (auto& g : m.groups) {
    if (g.name == "leg2") g.equations.pop_back();  // 15 coordinates, 14 equations
  }
  // The equation now in no group is a second diagnostic; this test looks at the group's own.
  const std::string text = model::WriteModelText(m);
  const int line = LineOf(text, "{name: leg2,");
  ASSERT_GT(line, 0);
  const QString path = TempPath("stewart-not-square.yaml");
  {
    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(text.c_str());
  }
  MainWindow window;
  ASSERT_TRUE(window.OpenFile(path));
  EXPECT_FALSE(window.execute_action()->isEnabled());
  MessagesPanel* panel = window.messages();
  int row = -1;
  for (int i = 0; i < panel->MessageCount(); ++i) {
    if (panel->topLevelItem(i)->text(MessagesPanel::kMessage).contains("too few equations"))
      row = i;
  }
  ASSERT_GE(row, 0);
  EXPECT_EQ(panel->topLevelItem(row)->text(MessagesPanel::kLine), QString::number(line));
  EXPECT_EQ(panel->topLevelItem(row)->text(MessagesPanel::kElement), "leg2");
  panel->Activate(row);
  EXPECT_EQ(window.group_tree()->SelectedGroup(), "leg2");
}

TEST(MainWindow, AHundredGroupModelIsDrawn) {
  EnsureApplication();
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = 99;
  MainWindow window;
  window.document()->Reset(synthetic::MakeScenarioModel(p), true);
  EXPECT_EQ(window.graph_view()->NodeCount(), 100);
  EXPECT_LT(window.graph_view()->NodeCentre("T").y(), window.graph_view()->NodeCentre("SG99").y());
  EXPECT_TRUE(window.last_check().coherent());
}

TEST(MainWindow, UndoRedoOfAScriptsEditRestoresTheValue) {
  EnsureApplication();
  MainWindow window;
  ASSERT_TRUE(window.OpenFile(kStewartFile));
  auto* max_threads = window.scripts_form()->findChild<QSpinBox*>("maxThreads");
  auto* threads = window.scripts_form()->findChild<QLineEdit*>("threads");
  ASSERT_NE(max_threads, nullptr);
  ASSERT_NE(threads, nullptr);
  const int before = window.document()->model().scripts.max_threads;

  max_threads->setValue(8);
  EXPECT_EQ(window.document()->model().scripts.max_threads, 8);
  threads->setText("2x4, 8x1");
  emit threads->editingFinished();
  const std::vector<std::pair<int, int>> pairs = {{2, 4}, {8, 1}};
  EXPECT_EQ(window.document()->model().scripts.threads, pairs);
  EXPECT_TRUE(window.document()->modified());
  EXPECT_TRUE(window.isWindowModified());

  QUndoStack* undo = window.document()->undo_stack();
  undo->undo();  // the pairs
  EXPECT_TRUE(window.document()->model().scripts.threads.empty());
  EXPECT_EQ(threads->text(), "");
  undo->undo();  // the maximum
  EXPECT_EQ(window.document()->model().scripts.max_threads, before);
  EXPECT_EQ(max_threads->value(), before);
  EXPECT_FALSE(window.document()->modified());
  undo->redo();
  undo->redo();
  EXPECT_EQ(window.document()->model().scripts.max_threads, 8);
  EXPECT_EQ(max_threads->value(), 8);
  EXPECT_EQ(threads->text(), "2x4, 8x1");

  // Text that is not a list of pairs is refused, and the field shows the model's value again.
  threads->setText("two by four");
  emit threads->editingFinished();
  EXPECT_EQ(window.document()->model().scripts.threads, pairs);
  EXPECT_EQ(threads->text(), "2x4, 8x1");
}

TEST(MainWindow, ClosingAModifiedModelAsksAndCancelKeepsIt) {
  EnsureApplication();
  MainWindow window;
  int asked = 0;
  QMessageBox::StandardButton answer = QMessageBox::Cancel;
  window.set_close_question([&](const QString&) {
    ++asked;
    return answer;
  });
  ASSERT_TRUE(window.NewModel("four-bar"));  // the empty document was clean: no question
  EXPECT_EQ(asked, 0);
  EXPECT_TRUE(window.document()->modified());
  EXPECT_EQ(window.document()->model().name, mechanisms::MakeMechanism("four-bar").name);

  EXPECT_FALSE(window.OpenFile(kStewartFile));  // Cancel
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(window.document()->model().name, mechanisms::MakeMechanism("four-bar").name);

  // Save, with the file name the injected Save As answers.
  const QString path = TempPath("four-bar.yaml");
  window.set_save_path_question([&] { return path; });
  answer = QMessageBox::Save;
  EXPECT_TRUE(window.OpenFile(kStewartFile));
  EXPECT_EQ(asked, 2);
  EXPECT_TRUE(QFile::exists(path));
  EXPECT_EQ(window.document()->path(), kStewartFile);
  EXPECT_TRUE(window.close());  // clean: closes without asking
  EXPECT_EQ(asked, 2);
}

TEST(MainWindow, EveryNewChoiceMakesAModel) {
  EnsureApplication();
  MainWindow window;
  window.set_close_question([](const QString&) { return QMessageBox::Discard; });
  const QStringList choices = NewModelChoices();
  EXPECT_GE(choices.size(), 7);  // empty, five mechanisms, scenario
  for (const QString& choice : choices) {
    ASSERT_TRUE(window.NewModel(choice)) << choice.toStdString();
    if (choice == kEmptyChoice) continue;
    EXPECT_TRUE(window.last_check().coherent()) << choice.toStdString();
    EXPECT_GT(window.graph_view()->NodeCount(), 0) << choice.toStdString();
  }
  // The scenario's default DAG: T then SG1..SG6.
  EXPECT_EQ(window.graph_view()->NodeCount(), 7);
  // A click on a node of the graph (a selection in its scene) selects the group in the tree.
  for (QGraphicsItem* item : window.graph_view()->scene()->items()) {
    if (item->data(0).toString() == "SG2") item->setSelected(true);
  }
  EXPECT_EQ(window.graph_view()->SelectedGroup(), "SG2");
  EXPECT_EQ(window.group_tree()->SelectedGroup(), "SG2");
}

// The Decompose action replaces a model's groups by its automatic decomposition, which the graph
// view then draws; one undo step takes it back.
TEST(MainWindow, DecomposeDrawsTheAutomaticGroups) {
  EnsureApplication();
  model::Model bare = mechanisms::MakeMechanism("stewart");
  bare.groups.clear();
  bare.connections.clear();
  MainWindow window;
  window.document()->Reset(bare, true);
  const int steps = window.document()->undo_stack()->count();
  auto* decompose = window.findChild<QAction*>("actionDecompose");
  ASSERT_NE(decompose, nullptr);
  decompose->trigger();
  EXPECT_EQ(window.document()->undo_stack()->count(), steps + 1);
  // P, u+v and w; per leg its anchor B and the rest of the leg.
  EXPECT_EQ(window.document()->model().groups.size(), 15u);
  EXPECT_EQ(window.graph_view()->NodeCount(), 15);
  EXPECT_LT(window.graph_view()->NodeCentre("P").y(), window.graph_view()->NodeCentre("B1").y());
  EXPECT_LT(window.graph_view()->NodeCentre("B1").y(),
            window.graph_view()->NodeCentre("D1+c1+n1+m1").y());
  window.document()->undo_stack()->undo();
  EXPECT_TRUE(window.document()->model().groups.empty());
}

}  // namespace
}  // namespace gesim::studio
