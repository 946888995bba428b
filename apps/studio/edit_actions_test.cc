// The main window's editing entries: Add (the dialog), Remove (the selected element) and
// Delete model.
#include <gtest/gtest.h>

#include <QAction>
#include <QFile>

#include "element_dialog.h"
#include "gesim/mechanisms/mechanisms.h"
#include "graph_view.h"
#include "group_tree.h"
#include "main_window.h"
#include "new_model.h"
#include "studio_test_app.h"
#include "view_state.h"

namespace gesim::studio {
namespace {

TEST(EditActions, TheToolbarHasAddRemoveAndDeleteModel) {
  EnsureApplication();
  MainWindow window;
  for (const char* name : {"actionAdd", "actionRemove", "actionDeleteModel"}) {
    EXPECT_NE(window.findChild<QAction*>(name), nullptr) << name;
  }
}

TEST(EditActions, RemoveTakesTheSelectedElementOrRefusesWithTheReason) {
  EnsureApplication();
  MainWindow window;
  window.document()->Reset(mechanisms::MakeMechanism("stewart"), true);
  QUndoStack* undo = window.document()->undo_stack();
  EXPECT_FALSE(window.RemoveSelected());  // nothing selected

  // B1 is used by constraints: refused, nothing changes.
  ASSERT_TRUE(window.group_tree()->SelectElement("B1"));
  EXPECT_FALSE(window.RemoveSelected());
  EXPECT_EQ(undo->count(), 0);
  EXPECT_NE(window.document()->model().FindPoint("B1"), nullptr);

  // An output goes, as one undo step.
  ASSERT_TRUE(window.group_tree()->SelectElement("leg1_length"));
  EXPECT_TRUE(window.RemoveSelected());
  EXPECT_EQ(undo->count(), 1);
  EXPECT_EQ(window.document()->model().outputs.size(), 5u);
  EXPECT_EQ(window.group_tree()->FindElement("leg1_length"), nullptr);
  undo->undo();
  EXPECT_EQ(window.document()->model().outputs.size(), 6u);

  // A group goes with its connection; its members stay, listed under "Model".
  ASSERT_TRUE(window.group_tree()->SelectElement("leg6"));
  EXPECT_TRUE(window.RemoveSelected());
  EXPECT_EQ(window.document()->model().FindGroup("leg6"), nullptr);
  EXPECT_EQ(window.document()->model().connections.size(), 5u);
  ASSERT_NE(window.group_tree()->FindElement("B6"), nullptr);
  EXPECT_EQ(window.group_tree()->FindElement("B6")->parent()->text(0), "Model");
  EXPECT_FALSE(window.last_check().coherent());  // its unknowns are now in no group
}

TEST(EditActions, RemovingAGroupOfTheDefaultScenarioDagKeepsTheOthers) {
  EnsureApplication();
  MainWindow window;
  window.document()->Reset(MakeNewModel(kScenarioChoice), true);
  ASSERT_TRUE(window.document()->model().groups.empty());
  ASSERT_TRUE(window.group_tree()->SelectElement("SG2"));
  EXPECT_TRUE(window.RemoveSelected());
  EXPECT_EQ(window.graph_view()->NodeCount(), 6);  // T and SG1, SG3..SG6
  EXPECT_EQ(window.document()->model().FindGroup("SG2"), nullptr);
  EXPECT_NE(window.document()->model().FindGroup("SG6"), nullptr);
  EXPECT_TRUE(window.last_check().coherent());
  window.document()->undo_stack()->undo();
  EXPECT_TRUE(window.document()->model().groups.empty());
  EXPECT_EQ(window.graph_view()->NodeCount(), 7);
}

TEST(EditActions, TheAddDialogAddsWhatTheFileWouldSay) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("stewart");
  AddElementDialog dialog(m);
  dialog.SetKind(ElementKind::kPoint);
  dialog.SetGroup("leg2");
  dialog.SetText("{name: Q, at: [1, 2, \"3*2\"]}");
  ASSERT_TRUE(dialog.TryAccept()) << dialog.ErrorText().toStdString();
  const model::Point* q = dialog.result().model.FindPoint("Q");
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->at[2].value, 6.0);
  EXPECT_EQ(dialog.result().model.FindGroup("leg2")->unknowns.back(), "Q");

  dialog.SetKind(ElementKind::kConstraint);
  dialog.SetText("{name: QX, kind: distance, points: [Q, A1], length: 1}");
  EXPECT_FALSE(dialog.TryAccept());  // the dialog's model has no Q
  EXPECT_TRUE(dialog.ErrorText().contains("'Q'")) << dialog.ErrorText().toStdString();
  dialog.SetText("{name: QX, kind: distance, points: [B2, A1], lenght: 1}");
  EXPECT_FALSE(dialog.TryAccept());
  EXPECT_TRUE(dialog.ErrorText().contains("lenght")) << dialog.ErrorText().toStdString();

  MainWindow window;
  window.document()->Reset(m, true);
  dialog.SetKind(ElementKind::kConnection);
  dialog.SetText("{from: leg1, to: leg2}");
  ASSERT_TRUE(dialog.TryAccept()) << dialog.ErrorText().toStdString();
  EXPECT_TRUE(window.ApplyEdit(dialog.result()));
  EXPECT_EQ(window.document()->model().connections.size(), m.connections.size() + 1);
  EXPECT_EQ(window.document()->undo_stack()->undoText(), "add connection leg1 -> leg2");
}

TEST(EditActions, DeleteModelAsksThenRemovesTheFileAndItsViewState) {
  EnsureApplication();
  MainWindow window;
  int asked = 0;
  bool answer = false;
  window.set_delete_question([&](const QString&) {
    ++asked;
    return answer;
  });
  EXPECT_FALSE(window.DeleteModel());  // never saved: nothing to delete, nothing asked
  EXPECT_EQ(asked, 0);

  const QString path = TempPath("stewart-to-delete.yaml");
  window.document()->Reset(mechanisms::MakeMechanism("stewart"), true);
  ASSERT_TRUE(window.SaveAs(path));
  ASSERT_TRUE(QFile::exists(path));
  ASSERT_TRUE(QFile::exists(ViewStatePath(path)));

  EXPECT_FALSE(window.DeleteModel());  // the answer is no
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(QFile::exists(path));
  EXPECT_EQ(window.document()->path(), path);

  answer = true;
  EXPECT_TRUE(window.DeleteModel());
  EXPECT_EQ(asked, 2);
  EXPECT_FALSE(QFile::exists(path));
  EXPECT_FALSE(QFile::exists(ViewStatePath(path)));
  EXPECT_TRUE(window.document()->path().isEmpty());
  EXPECT_TRUE(model::SameModel(window.document()->model(), MakeNewModel(kEmptyChoice)));
  EXPECT_FALSE(window.document()->modified());
}

}  // namespace
}  // namespace gesim::studio
