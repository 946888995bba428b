#include "model_actions.h"

#include <gtest/gtest.h>

#include <QFile>
#include <string>

#include "document.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"
#include "model_checker.h"
#include "new_model.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

using model::Model;

// The group of `m` that owns `name`; "" when none.
std::string Owner(const Model& m, const std::string& name) {
  for (const auto& g : m.groups) {
    for (const auto* list : {&g.unknowns, &g.equations}) {
      for (const auto& n : *list) {
        if (n == name) return g.name;
      }
    }
  }
  return "";
}

// Applies one action to the document, failing the test with its refusal.
void Apply(Document* doc, const ActionResult& r, int* steps) {
  QString error;
  ASSERT_TRUE(ApplyAction(doc, r, &error)) << error.toStdString();
  ++*steps;
}

TEST(ModelActions, BuildTheStewartPlatformFromAnEmptyDocument) {
  EnsureApplication();
  // What `gesim new stewart` writes, read back as the CLI reads it.
  const Model generated = mechanisms::MakeMechanism("stewart");
  const model::ReadResult expected = model::ReadModelText(model::WriteModelText(generated));
  ASSERT_TRUE(expected.ok());

  Document doc;
  doc.Reset(MakeNewModel(kEmptyChoice), false);
  const Model empty = doc.model();
  int steps = 0;
  // One element per action, only through the actions' API. Groups go first (empty) so that each
  // element joins its group as it is added; groups and constraints in reverse order, so that
  // the built model differs from the generator's in order only.
  Apply(&doc, SetProperties(doc.model(), PropertiesOf(generated)), &steps);
  for (const auto& p : generated.parameters) Apply(&doc, AddParameter(doc.model(), p), &steps);
  for (auto g = generated.groups.rbegin(); g != generated.groups.rend(); ++g) {
    model::Group shell;
    shell.name = g->name;
    Apply(&doc, AddGroup(doc.model(), shell), &steps);
  }
  for (const auto& c : generated.connections) {
    Apply(&doc, AddConnection(doc.model(), c.from, c.to), &steps);
  }
  for (const auto& p : generated.points) {
    Apply(&doc, AddPoint(doc.model(), p, Owner(generated, p.name)), &steps);
  }
  for (const auto& v : generated.vectors) {
    Apply(&doc, AddVector(doc.model(), v, Owner(generated, v.name)), &steps);
  }
  for (auto c = generated.constraints.rbegin(); c != generated.constraints.rend(); ++c) {
    Apply(&doc, AddConstraint(doc.model(), *c, Owner(generated, c->name)), &steps);
  }
  for (const auto& d : generated.drivers) {
    Apply(&doc, AddDriver(doc.model(), d, Owner(generated, d.name)), &steps);
  }
  for (const auto& o : generated.outputs) Apply(&doc, AddOutput(doc.model(), o), &steps);
  if (HasFatalFailure()) return;

  // One undo step per action.
  EXPECT_EQ(doc.undo_stack()->count(), steps);
  const int elements = static_cast<int>(generated.points.size() + generated.vectors.size() +
                                        generated.constraints.size() + generated.drivers.size() +
                                        generated.groups.size() + generated.connections.size() +
                                        generated.outputs.size() + generated.parameters.size());
  EXPECT_EQ(steps, elements + 1);  // + the properties
  EXPECT_TRUE(CheckModel(doc.model()).coherent());
  EXPECT_FALSE(model::SameModel(doc.model(), generated));          // the order differs ...
  EXPECT_TRUE(model::SameModelUpToOrder(doc.model(), generated));  // ... nothing else

  // Saved and reopened: the same model as the generator's file, up to ordering.
  const QString path = TempPath("stewart-built.yaml");
  QString error;
  ASSERT_TRUE(doc.SaveAs(path, &error)) << error.toStdString();
  Document reopened;
  ASSERT_TRUE(reopened.Open(path, &error)) << error.toStdString();
  EXPECT_TRUE(model::SameModelUpToOrder(reopened.model(), expected.model));
  EXPECT_TRUE(reopened.Check().coherent());

  // Undoing every step gives the empty model back.
  for (int i = 0; i < steps; ++i) doc.undo_stack()->undo();
  EXPECT_TRUE(model::SameModel(doc.model(), empty));
  EXPECT_FALSE(doc.undo_stack()->canUndo());
}

// A small planar model: a fixed point A, an unknown point B in group g, a distance AB of length
// 2*L (parameter L) and an output of that distance.
Model Small() {
  Model m;
  m.dimension = 2;
  m = AddParameter(m, {"L", 0.5, {}}).model;
  model::Group g;
  g.name = "g";
  m = AddGroup(m, g).model;
  g.name = "h";
  m = AddGroup(m, g).model;
  m = AddConnection(m, "g", "h").model;
  m = AddPoint(m, {"A", {0.0, 0.0}, true, {}}).model;
  m = AddPoint(m, {"B", {1.0, 0.0}, false, {}}, "g").model;
  model::Constraint ab;
  ab.name = "AB";
  ab.kind = model::Constraint::Kind::kDistance;
  ab.points = {"A", "B"};
  ab.length = model::Scalar(1.0, "2*L");
  m = AddConstraint(m, ab, "g").model;
  model::Output o;
  o.name = "AB_length";
  o.points = {"A", "B"};
  m = AddOutput(m, o).model;
  return m;
}

TEST(ModelActions, RemovingAPointThatAConstraintUsesIsRefusedAndNamesTheUsers) {
  const Model m = Small();
  ASSERT_EQ(m.constraints.size(), 1u);
  ASSERT_EQ(m.outputs.size(), 1u);
  const ActionResult r = RemoveElement(m, {ElementKind::kPoint, "B"});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("constraint AB"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("output AB_length"), std::string::npos) << r.error;
  EXPECT_TRUE(model::SameModel(r.model, m));

  // Once its users are gone, the point goes, and with it its place in group g.
  Model fewer = RemoveElement(m, {ElementKind::kOutput, "AB_length"}).model;
  const ActionResult c = RemoveElement(fewer, {ElementKind::kConstraint, "AB"});
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_TRUE(c.model.FindGroup("g")->equations.empty());
  const ActionResult p = RemoveElement(c.model, {ElementKind::kPoint, "B"});
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.model.FindPoint("B"), nullptr);
  EXPECT_TRUE(p.model.FindGroup("g")->unknowns.empty());
  EXPECT_EQ(p.summary, "remove point B");
}

TEST(ModelActions, RemovingAUsedParameterIsRefusedAndAnUnusedOneGoes) {
  const Model m = Small();
  const ActionResult r = RemoveElement(m, {ElementKind::kParameter, "L"});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("AB"), std::string::npos) << r.error;
  Model unused = AddParameter(m, {"M", 3.0, {}}).model;
  const ActionResult u = RemoveElement(unused, {ElementKind::kParameter, "M"});
  ASSERT_TRUE(u.ok()) << u.error;
  EXPECT_EQ(u.model.parameters.size(), 1u);
}

TEST(ModelActions, RemovingAGroupTakesItsConnectionsAndLeavesItsMembers) {
  const Model m = Small();
  const ActionResult r = RemoveElement(m, {ElementKind::kGroup, "g"});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.model.FindGroup("g"), nullptr);
  EXPECT_TRUE(r.model.connections.empty());
  EXPECT_NE(r.model.FindPoint("B"), nullptr);
  EXPECT_NE(r.model.FindConstraint("AB"), nullptr);
  const ActionResult c = RemoveElement(m, {ElementKind::kConnection, ConnectionName("g", "h")});
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_TRUE(c.model.connections.empty());
  EXPECT_EQ(c.model.groups.size(), 2u);
  EXPECT_FALSE(RemoveElement(m, {ElementKind::kConnection, ConnectionName("h", "g")}).ok());
  EXPECT_FALSE(RemoveElement(m, {ElementKind::kDriver, "nothing"}).ok());
}

TEST(ModelActions, AddRefusesWhatWouldBreakTheModel) {
  const Model m = Small();
  // A taken name, in the shared namespace of points and vectors.
  EXPECT_FALSE(AddVector(m, {"B", {1.0, 0.0}, false, {}}).ok());
  // Three coordinates in a planar model.
  const ActionResult three = AddPoint(m, {"C", {1.0, 0.0, 0.0}, false, {}});
  EXPECT_FALSE(three.ok());
  EXPECT_NE(three.error.find("2D"), std::string::npos) << three.error;
  // A constraint naming a point the model lacks.
  model::Constraint bc;
  bc.name = "BC";
  bc.points = {"B", "C"};
  const ActionResult missing = AddConstraint(m, bc);
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.find("'C'"), std::string::npos) << missing.error;
  // A group that does not exist; a fixed point in a group.
  EXPECT_FALSE(AddPoint(m, {"C", {1.0, 0.0}, false, {}}, "nowhere").ok());
  EXPECT_FALSE(AddPoint(m, {"C", {1.0, 0.0}, true, {}}, "g").ok());
  // A member of another group; a cycle; a connection twice; a bad parameter name.
  model::Group k;
  k.name = "k";
  k.unknowns = {"B"};
  const ActionResult owned = AddGroup(m, k);
  EXPECT_FALSE(owned.ok());
  EXPECT_NE(owned.error.find("group 'g'"), std::string::npos) << owned.error;
  const ActionResult cycle = AddConnection(m, "h", "g");
  EXPECT_FALSE(cycle.ok());
  EXPECT_NE(cycle.error.find("cycle"), std::string::npos) << cycle.error;
  EXPECT_FALSE(AddConnection(m, "g", "h").ok());
  EXPECT_FALSE(AddParameter(m, {"pi", 3.0, {}}).ok());
  EXPECT_FALSE(AddParameter(m, {"2L", 3.0, {}}).ok());
  // The dimension stays while there are points.
  ModelProperties p = PropertiesOf(m);
  p.dimension = 3;
  EXPECT_FALSE(SetProperties(m, p).ok());
  // Every refusal hands the model back unchanged, so a refused action is no edit.
  EXPECT_TRUE(model::SameModel(cycle.model, m));
}

TEST(ModelActions, ScenarioGroupsHaveASizeAndNoMembers) {
  Model m = MakeNewModel(kScenarioChoice);
  model::Group g;
  g.name = "X";
  g.size = 20;
  g.sparsity = 50;
  const ActionResult r = AddGroup(m, g);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.model.FindGroup("X")->size, 20);
  // The default DAG (T, SG1..SG6 after T) was written out first, and stays.
  ASSERT_TRUE(m.groups.empty());
  EXPECT_EQ(r.model.groups.size(), 8u);
  EXPECT_EQ(r.model.connections.size(), 6u);
  EXPECT_NE(r.model.FindGroup("SG6"), nullptr);
  EXPECT_TRUE(CheckModel(r.model).coherent());
  g.name = "Y";
  g.unknowns = {"P"};
  EXPECT_FALSE(AddGroup(m, g).ok());
  EXPECT_FALSE(AddPoint(m, {"P", {0.0, 0.0, 0.0}, false, {}}).ok());

  // Removing one group of the default DAG keeps the others, with their sizes.
  const ActionResult removed = RemoveElement(m, {ElementKind::kGroup, "SG3"});
  ASSERT_TRUE(removed.ok()) << removed.error;
  EXPECT_EQ(removed.model.groups.size(), 6u);
  EXPECT_EQ(removed.model.connections.size(), 5u);
  EXPECT_TRUE(CheckModel(removed.model).coherent());
  const ActionResult connected = AddConnection(m, "SG1", "SG2");
  ASSERT_TRUE(connected.ok()) << connected.error;
  EXPECT_EQ(connected.model.connections.size(), 7u);
  EXPECT_FALSE(AddConnection(m, "SG1", "SG9").ok());
}

TEST(ModelActions, ARefusedActionPushesNoEdit) {
  EnsureApplication();
  Document doc;
  doc.Reset(Small(), false);
  QString error;
  EXPECT_FALSE(ApplyAction(&doc, RemoveElement(doc.model(), {ElementKind::kPoint, "A"}), &error));
  EXPECT_TRUE(error.contains("constraint AB")) << error.toStdString();
  EXPECT_EQ(doc.undo_stack()->count(), 0);
  EXPECT_TRUE(ApplyAction(&doc, RemoveElement(doc.model(), {ElementKind::kOutput, "AB_length"})));
  EXPECT_EQ(doc.undo_stack()->count(), 1);
  EXPECT_EQ(doc.undo_stack()->undoText(), "remove output AB_length");
}

TEST(ModelActions, DecomposeWritesTheAutomaticGroupsInOneUndoStep) {
  EnsureApplication();
  model::Model bare = mechanisms::MakeMechanism("four-bar");
  bare.groups.clear();
  bare.connections.clear();
  Document doc;
  doc.Reset(bare, true);
  QString error;
  ASSERT_TRUE(ApplyAction(&doc, Decompose(doc.model()), &error)) << error.toStdString();
  ASSERT_EQ(doc.model().groups.size(), 2u);
  EXPECT_EQ(doc.model().groups[0].name, "B");
  EXPECT_EQ(doc.model().groups[1].name, "C");
  ASSERT_EQ(doc.model().connections.size(), 1u);
  EXPECT_EQ(doc.undo_stack()->count(), 1);
  EXPECT_EQ(doc.undo_stack()->undoText(), "decompose into 2 groups");
  doc.undo_stack()->undo();
  EXPECT_TRUE(doc.model().groups.empty());
}

TEST(ModelActions, DecomposeRefusesAScenarioAndASingularStructure) {
  model::Model scenario;
  scenario.scenario = model::Scenario{};
  EXPECT_NE(Decompose(scenario).error.find("synthetic scenario"), std::string::npos);
  // Two drivers of B.x and nothing for B.y.
  model::Model m;
  m.dimension = 2;
  model::Point b;
  b.name = "B";
  b.at = {1.0, 0.0};
  m.points.push_back(b);
  for (const char* name : {"d1", "d2"}) {
    model::Driver d;
    d.name = name;
    d.point = "B";
    d.axis = 0;
    m.drivers.push_back(d);
  }
  const ActionResult r = Decompose(m);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("structurally singular"), std::string::npos) << r.error;
  EXPECT_TRUE(r.model.groups.empty());
}

}  // namespace
}  // namespace gesim::studio
