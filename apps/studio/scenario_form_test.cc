#include "scenario_form.h"

#include <gtest/gtest.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QSpinBox>

#include "document.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_reader.h"
#include "gesim/synthetic/synthetic_system.h"
#include "graph_view.h"
#include "main_window.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

TEST(ScenarioForm, EditsTheScenarioUndoablyAndTheGraphFollows) {
  EnsureApplication();
  MainWindow window;
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = 3;
  window.document()->Reset(synthetic::MakeScenarioModel(p), false);
  auto* form = window.findChild<ScenarioForm*>();
  ASSERT_NE(form, nullptr);
  auto* num_sg = form->findChild<QSpinBox*>("numSG");
  auto* dim_sg = form->findChild<QSpinBox*>("dimSG");
  auto* pattern = form->findChild<QComboBox*>("pattern");
  auto* t_end = form->findChild<QDoubleSpinBox*>("tEnd");
  ASSERT_TRUE(num_sg && dim_sg && pattern && t_end);
  EXPECT_EQ(num_sg->value(), 3);
  EXPECT_EQ(window.graph_view()->NodeCount(), 4);

  num_sg->setValue(5);
  dim_sg->setValue(40);
  pattern->setCurrentText("banded");
  t_end->setValue(0.25);
  const model::Model& m = window.document()->model();
  ASSERT_TRUE(m.scenario.has_value());
  EXPECT_EQ(m.scenario->num_sg, 5);
  EXPECT_EQ(m.scenario->dim_sg, 40);
  EXPECT_EQ(m.scenario->pattern, model::Scenario::Pattern::kBanded);
  EXPECT_DOUBLE_EQ(m.settings.t_end.value, 0.25);
  EXPECT_EQ(window.graph_view()->NodeCount(), 6);  // T and SG1..SG5, redrawn
  EXPECT_TRUE(window.last_check().coherent());

  // What the form wrote is what a saved file reads back.
  ASSERT_TRUE(window.SaveAs(TempPath("scenario-form.yaml")));
  const model::Model read = model::LoadModel(TempPath("scenario-form.yaml").toStdString());
  ASSERT_TRUE(read.scenario.has_value());
  EXPECT_EQ(read.scenario->num_sg, 5);
  EXPECT_EQ(read.scenario->dim_sg, 40);
  EXPECT_DOUBLE_EQ(read.settings.t_end.value, 0.25);

  // One undo step per field, and the form shows the values again.
  QUndoStack* undo = window.document()->undo_stack();
  for (int k = 0; k < 4; ++k) undo->undo();
  EXPECT_EQ(window.document()->model().scenario->num_sg, 3);
  EXPECT_EQ(window.document()->model().scenario->dim_sg, p.scenario.dim_sg);
  EXPECT_EQ(window.document()->model().scenario->pattern, model::Scenario::Pattern::kRandom);
  EXPECT_EQ(num_sg->value(), 3);
  EXPECT_EQ(pattern->currentText(), "random");
  EXPECT_EQ(window.graph_view()->NodeCount(), 4);
}

TEST(ScenarioForm, AMechanismHasTheTimeSpanOnly) {
  EnsureApplication();
  Document document;
  document.Reset(mechanisms::MakeMechanism("slider-crank"), false);
  ScenarioForm form(&document);
  auto* scenario = form.findChild<QGroupBox*>("scenarioBox");
  auto* t_incr = form.findChild<QDoubleSpinBox*>("tIncr");
  ASSERT_TRUE(scenario && t_incr);
  EXPECT_FALSE(scenario->isVisibleTo(&form));  // a mechanism has no scenario numbers
  t_incr->setValue(0.002);
  EXPECT_DOUBLE_EQ(document.model().settings.t_incr.value, 0.002);
  EXPECT_FALSE(document.model().scenario.has_value());
  document.undo_stack()->undo();
  EXPECT_DOUBLE_EQ(t_incr->value(),
                   mechanisms::MakeMechanism("slider-crank").settings.t_incr.value);
}

}  // namespace
}  // namespace gesim::studio
