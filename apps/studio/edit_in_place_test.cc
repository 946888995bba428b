// Edit…: the selected element in its dialog, replaced in place as one undo step.
#include <gtest/gtest.h>

#include <QAction>

#include "element_dialog.h"
#include "element_text.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"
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
  // A group the file does not write (the slider-crank's automatic decomposition) has no text.
  AddElementDialog group_dialog(m);
  EXPECT_FALSE(group_dialog.SetEditing({ElementKind::kGroup, "nowhere"}));
}

// Edits the element selected in the window with `text`; the model before, for the undo check.
struct EditOutcome {
  bool accepted = false;
  QString title;
  QString error;
  int steps_added = 0;
};

EditOutcome EditInWindow(MainWindow* window, const QString& element, const QString& text) {
  EditOutcome out;
  if (!window->group_tree()->SelectElement(element)) return out;
  const int steps = window->document()->undo_stack()->count();
  out.accepted = window->EditSelected([&](AddElementDialog* dialog) {
    out.title = dialog->windowTitle();
    dialog->SetText(text);
    const bool ok = dialog->TryAccept();
    out.error = dialog->ErrorText();
    return ok;
  });
  out.steps_added = window->document()->undo_stack()->count() - steps;
  return out;
}

model::Model ByHand() {
  return model::LoadModel(GESIM_SOURCE_DIR "/models/slider-crank-by-hand.yaml");
}

TEST(EditInPlace, AParameterValueIsOneUndoStepAndReachesItsExpressions) {
  EnsureApplication();
  MainWindow window;
  const model::Model m = ByHand();
  window.document()->Reset(m, false);
  const EditOutcome r = EditInWindow(&window, "r", "{name: r, value: 0.125}");
  ASSERT_TRUE(r.accepted) << r.error.toStdString();
  EXPECT_EQ(r.title, "Edit parameter r");
  EXPECT_EQ(r.steps_added, 1);
  const model::Model& edited = window.document()->model();
  EXPECT_EQ(edited.parameters[0].value.value, 0.125);
  EXPECT_EQ(edited.FindConstraint("crank")->length.value, 0.125);
  // B starts at [r, 0]: the mechanism view shows it there.
  EXPECT_EQ(edited.FindPoint("B")->at[0].value, 0.125);
  EXPECT_EQ(window.mechanism()->view()->positions().points[2][0], 0.125);
  window.document()->undo_stack()->undo();
  EXPECT_EQ(model::WriteModelText(window.document()->model()), model::WriteModelText(m));
}

TEST(EditInPlace, AGroupAndAConnectionAreEditedInPlace) {
  EnsureApplication();
  MainWindow window;
  const model::Model m = ByHand();
  window.document()->Reset(m, false);
  const std::string before = model::WriteModelText(m);
  const EditOutcome g =
      EditInWindow(&window, "rod", "{name: slider_rod, unknowns: [C], equations: [rod, slider]}");
  ASSERT_TRUE(g.accepted) << g.error.toStdString();
  EXPECT_EQ(g.title, "Edit group rod");
  EXPECT_EQ(g.steps_added, 1);
  EXPECT_EQ(window.document()->model().groups[1].name, "slider_rod");
  EXPECT_EQ(window.document()->model().connections[0].to, "slider_rod");
  // The graph follows: its node has the new name.
  EXPECT_TRUE(window.group_tree()->SelectElement("slider_rod"));

  // The connection reversed: crank then follows the renamed group.
  const EditOutcome c =
      EditInWindow(&window, "crank -> slider_rod", "{from: slider_rod, to: crank}");
  ASSERT_TRUE(c.accepted) << c.error.toStdString();
  EXPECT_EQ(c.title, "Edit connection crank -> slider_rod");
  EXPECT_EQ(c.steps_added, 1);
  ASSERT_EQ(window.document()->model().connections.size(), 1u);
  EXPECT_EQ(window.document()->model().connections[0].from, "slider_rod");
  EXPECT_EQ(window.document()->model().connections[0].to, "crank");

  window.document()->undo_stack()->undo();
  window.document()->undo_stack()->undo();
  EXPECT_EQ(model::WriteModelText(window.document()->model()), before);
}

TEST(EditInPlace, ARefusedEditChangesNothingAndSaysWhy) {
  EnsureApplication();
  MainWindow window;
  const model::Model m = ByHand();
  window.document()->Reset(m, false);
  const std::string before = model::WriteModelText(m);
  struct Case {
    QString element, text, reason;
  };
  for (const Case& k : {
           // A name collision, a used parameter renamed, an unknown group, a member of another
           // group, a cycle.
           Case{"rod", "{name: crank, unknowns: [C], equations: [rod, slider]}", "exists already"},
           Case{"l", "{name: rod_length, value: 0.35}", "used by"},
           Case{"crank -> rod", "{from: crank, to: piston}", "'piston'"},
           Case{"rod", "{name: rod, unknowns: [C, B], equations: [rod, slider]}", "'crank'"},
           Case{"crank", "{name: crank, unknowns: [B], equations: [crank, crank_angle, rod]}",
                "already"},
       }) {
    const EditOutcome r = EditInWindow(&window, k.element, k.text);
    EXPECT_FALSE(r.accepted) << k.text.toStdString();
    EXPECT_TRUE(r.error.contains(k.reason)) << r.error.toStdString();
    EXPECT_EQ(r.steps_added, 0);
    EXPECT_EQ(model::WriteModelText(window.document()->model()), before) << k.text.toStdString();
  }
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
