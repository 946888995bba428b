// Edit…: the selected element in its dialog, replaced in place as one undo step.
#include <gtest/gtest.h>

#include <QAction>

#include "element_dialog.h"
#include "element_text.h"
#include "gesim/mechanisms/mechanisms.h"
#include "group_tree.h"
#include "main_window.h"
#include "mechanism_panel.h"
#include "mechanism_view.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

TEST(EditInPlace, TheSelectedPointIsReplacedAsOneUndoStep) {
  EnsureApplication();
  MainWindow window;
  const model::Model m = mechanisms::MakeMechanism("stewart");
  window.document()->Reset(m, true);
  ASSERT_NE(window.findChild<QAction*>("actionEdit"), nullptr);
  ASSERT_TRUE(window.group_tree()->SelectElement("B1"));
  const int steps = window.document()->undo_stack()->count();
  QString shown;
  ASSERT_TRUE(window.EditSelected([&](AddElementDialog* dialog) {
    shown = dialog->windowTitle();
    dialog->SetText("{name: B1, at: [0.5, -0.5, 1.25]}");
    return dialog->TryAccept();
  }));
  EXPECT_EQ(shown, "Edit point B1");
  EXPECT_EQ(window.document()->undo_stack()->count(), steps + 1);
  const model::Point* b1 = window.document()->model().FindPoint("B1");
  ASSERT_NE(b1, nullptr);
  EXPECT_EQ(b1->at[2].value, 1.25);
  // Same place in the list and in its group: only the coordinates differ.
  EXPECT_EQ(window.document()->model().points[2].name, "B1");
  EXPECT_EQ(window.document()->model().FindGroup("leg1")->unknowns, m.FindGroup("leg1")->unknowns);
  EXPECT_EQ(window.mechanism()->view()->positions().points[2], (model::Vec3{0.5, -0.5, 1.25}));
  window.document()->undo_stack()->undo();
  EXPECT_TRUE(model::SameModel(window.document()->model(), m));
}

TEST(EditInPlace, TheDialogStartsFromTheElementAsWrittenAndShowsRefusals) {
  EnsureApplication();
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  AddElementDialog dialog(m);
  ASSERT_TRUE(dialog.SetEditing({ElementKind::kConstraint, "rod_length"}));
  // OK on the unchanged text changes nothing.
  ASSERT_TRUE(dialog.TryAccept()) << dialog.ErrorText().toStdString();
  EXPECT_TRUE(model::SameModel(dialog.result().model, m));
  dialog.SetText("{name: rod_length, kind: distance, points: [B, Nowhere], length: 0.35}");
  EXPECT_FALSE(dialog.TryAccept());
  EXPECT_TRUE(dialog.ErrorText().contains("Nowhere")) << dialog.ErrorText().toStdString();
  dialog.SetText("{name: rod_length, kind: distance, points: [B, C], lenght: 0.35}");
  EXPECT_FALSE(dialog.TryAccept());
  EXPECT_TRUE(dialog.ErrorText().contains("lenght")) << dialog.ErrorText().toStdString();
  // Groups and connections are not edited in place.
  AddElementDialog group_dialog(m);
  EXPECT_FALSE(group_dialog.SetEditing({ElementKind::kGroup, "crank"}));
}

TEST(EditInPlace, EditWithoutASelectionRefuses) {
  EnsureApplication();
  MainWindow window;
  window.document()->Reset(mechanisms::MakeMechanism("slider-crank"), true);
  window.group_tree()->clearSelection();
  window.group_tree()->setCurrentItem(nullptr);
  EXPECT_FALSE(window.EditSelected([](AddElementDialog*) { return true; }));
}

}  // namespace
}  // namespace gesim::studio
