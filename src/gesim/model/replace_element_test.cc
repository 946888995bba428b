#include "gesim/model/replace_element.h"

#include <gtest/gtest.h>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace gesim::model::edit {
namespace {

const char* kCrank = R"(gesim: 1
name: crank
dimension: 2
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [0.1, 0]}
  - {name: C, at: [0.4, 0]}
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank_length, kind: distance, points: [A, B], length: 0.1}
  - {name: rod_length, kind: distance, points: [B, C], length: 0.3}
drivers:
  - {name: turn, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: 1}}
groups:
  - {name: crank, unknowns: [B], equations: [crank_length, turn]}
outputs:
  - {name: reach, kind: distance, points: [A, C]}
)";

Model Read(const std::string& text) {
  ReadResult r = ReadModelText(text, "crank.yaml");
  EXPECT_TRUE(r.ok());
  return r.model;
}

Model Item(const Model& context, const std::string& section, const std::string& text) {
  ReadResult r = ReadElementText(context, section, text);
  EXPECT_TRUE(r.ok()) << text;
  return r.model;
}

TEST(ReplaceElementTest, APointKeepsItsPlaceAndItsGroup) {
  const Model m = Read(kCrank);
  const EditResult r =
      ReplaceElement(m, {ElementKind::kPoint, "B"}, Item(m, "points", "{name: B, at: [0, 0.1]}"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.summary, "edit point B");
  ASSERT_EQ(r.model.points.size(), 3u);
  EXPECT_EQ(r.model.points[1].name, "B");
  EXPECT_EQ(r.model.points[1].at[1].value, 0.1);
  EXPECT_EQ(r.model.groups[0].unknowns, (std::vector<std::string>{"B"}));
  // Nothing else changed: putting the old point back gives the model again.
  const EditResult back = ReplaceElement(r.model, {ElementKind::kPoint, "B"},
                                         Item(m, "points", "{name: B, at: [0.1, 0]}"));
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_TRUE(SameModel(back.model, m));
}

TEST(ReplaceElementTest, AConstraintKeepsItsPlaceInItsGroupsEquations) {
  const Model m = Read(kCrank);
  const EditResult r = ReplaceElement(
      m, {ElementKind::kConstraint, "crank_length"},
      Item(m, "constraints", "{name: crank_length, kind: distance, points: [A, B], length: 0.2}"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.model.constraints[0].name, "crank_length");
  EXPECT_EQ(r.model.constraints[0].length.value, 0.2);
  EXPECT_EQ(r.model.groups[0].equations, (std::vector<std::string>{"crank_length", "turn"}));
}

TEST(ReplaceElementTest, ANewNameRenamesEveryUse) {
  const Model m = Read(kCrank);
  const EditResult r =
      ReplaceElement(m, {ElementKind::kPoint, "B"}, Item(m, "points", "{name: Pin, at: [0.1, 0]}"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.model.points[1].name, "Pin");
  EXPECT_EQ(r.model.constraints[0].points, (std::vector<std::string>{"A", "Pin"}));
  EXPECT_EQ(r.model.groups[0].unknowns, (std::vector<std::string>{"Pin"}));
  EXPECT_EQ(r.model.drivers[0].b.to, "Pin");
}

TEST(ReplaceElementTest, WhatAddRefusesIsRefusedAndTheModelStays) {
  const Model m = Read(kCrank);
  // A fixed point in a group, a name another point has, a missing point, a missing element.
  const EditResult fixed = ReplaceElement(m, {ElementKind::kPoint, "B"},
                                          Item(m, "points", "{name: B, fixed: [0.1, 0]}"));
  EXPECT_FALSE(fixed.ok());
  EXPECT_NE(fixed.error.find("fixed"), std::string::npos) << fixed.error;
  EXPECT_TRUE(SameModel(fixed.model, m));
  EXPECT_FALSE(
      ReplaceElement(m, {ElementKind::kPoint, "B"}, Item(m, "points", "{name: C, at: [0, 0]}"))
          .ok());
  const EditResult missing = ReplaceElement(
      m, {ElementKind::kConstraint, "rod_length"},
      Item(m, "constraints", "{name: rod_length, kind: distance, points: [B, Z], length: 0.3}"));
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.find("Z"), std::string::npos) << missing.error;
  EXPECT_FALSE(
      ReplaceElement(m, {ElementKind::kPoint, "Q"}, Item(m, "points", "{name: Q, at: [0, 0]}"))
          .ok());
  EXPECT_FALSE(ReplaceElement(m, {ElementKind::kPoint, "B"}, Model()).ok());
  EXPECT_FALSE(ReplaceElement(m, {ElementKind::kGroup, "crank"}, Model()).ok());
  EXPECT_FALSE(ReplaceElement(m, {ElementKind::kParameter, "none"}, Model()).ok());
}

TEST(ReplaceElementTest, TheItemTextReadsBackAsTheElement) {
  const Model m = Read(kCrank);
  EXPECT_EQ(ElementItemText(m, {ElementKind::kPoint, "B"}), "{name: B, at: [0.1, 0]}");
  for (const ElementRef& e :
       {ElementRef{ElementKind::kConstraint, "rod_length"},
        ElementRef{ElementKind::kDriver, "turn"}, ElementRef{ElementKind::kOutput, "reach"},
        ElementRef{ElementKind::kVector, "ex"}}) {
    const std::string text = ElementItemText(m, e);
    ASSERT_FALSE(text.empty()) << e.name;
    const char* section = e.kind == ElementKind::kConstraint ? "constraints"
                          : e.kind == ElementKind::kDriver   ? "drivers"
                          : e.kind == ElementKind::kOutput   ? "outputs"
                                                             : "vectors";
    // Replacing the element by its own text changes nothing.
    const EditResult same = ReplaceElement(m, e, Item(m, section, text));
    ASSERT_TRUE(same.ok()) << same.error;
    EXPECT_TRUE(SameModel(same.model, m)) << text;
  }
  EXPECT_EQ(ElementItemText(m, {ElementKind::kPoint, "none"}), "");
}

// Three groups in a chain, with parameters the coordinates and lengths use.
const char* kChain = R"(gesim: 1
name: chain
dimension: 2
parameters:
  - {name: h, value: 0.05}
  - {name: L, value: 2*h}
  - {name: spare, value: 7}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [L, 0]}
  - {name: C, at: [0.4, 0]}
  - {name: D, at: [0.5, 0]}
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank_length, kind: distance, points: [A, B], length: L}
  - {name: rod_length, kind: distance, points: [B, C], length: 0.3}
  - {name: tail_length, kind: distance, points: [C, D], length: 0.1}
drivers:
  - {name: turn, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: 1}}
groups:
  - {name: crank, unknowns: [B], equations: [crank_length, turn]}
  - {name: rod, unknowns: [C], equations: [rod_length]}
  - {name: tail, unknowns: [D], equations: [tail_length]}
connections:
  - {from: crank, to: rod}
  - {from: rod, to: tail}
)";

// The edit, then the old item's text put back: the written model is the original's again.
void ExpectUndoneByOldText(const Model& m, const EditResult& r, const ElementRef& edited,
                           const ElementRef& now, const std::string& section) {
  ASSERT_TRUE(r.ok()) << r.error;
  const std::string old_text = ElementItemText(m, edited);
  ASSERT_FALSE(old_text.empty());
  const EditResult back = ReplaceElement(r.model, now, Item(r.model, section, old_text));
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(WriteModelText(back.model), WriteModelText(m));
}

TEST(ReplaceElementTest, AParameterValueReachesEveryExpressionThatNamesIt) {
  const Model m = Read(kChain);
  ASSERT_EQ(m.FindPoint("B")->at[0].value, 0.1);
  const EditResult r = ReplaceElement(m, {ElementKind::kParameter, "h"},
                                      Item(m, "parameters", "{name: h, value: 0.125}"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.summary, "edit parameter h");
  EXPECT_EQ(r.model.parameters[0].value.value, 0.125);
  EXPECT_EQ(r.model.parameters[1].value.value, 0.25);  // L = 2*h
  EXPECT_EQ(r.model.FindPoint("B")->at[0].value, 0.25);
  EXPECT_EQ(r.model.FindPoint("B")->at[0].text, "L");
  EXPECT_EQ(r.model.FindConstraint("crank_length")->length.value, 0.25);
  // Only h's line of the written model changed.
  std::string expected = WriteModelText(m);
  const std::string old_line = "{name: h, value: 0.05}";
  expected.replace(expected.find(old_line), old_line.size(), "{name: h, value: 0.125}");
  EXPECT_EQ(WriteModelText(r.model), expected);
  ExpectUndoneByOldText(m, r, {ElementKind::kParameter, "h"}, {ElementKind::kParameter, "h"},
                        "parameters");
}

TEST(ReplaceElementTest, AParameterMayBecomeAnExpressionOfTheOnesAboveIt) {
  const Model m = Read(kChain);
  const EditResult r = ReplaceElement(m, {ElementKind::kParameter, "L"},
                                      Item(m, "parameters", "{name: L, value: 3*h}"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_NEAR(r.model.FindConstraint("crank_length")->length.value, 0.15, 1e-15);
  EXPECT_EQ(r.model.parameters[1].value.text, "3*h");
  // A parameter below it is not defined yet where L is read: refused, with the reader's reason.
  const EditResult later = ReplaceElement(m, {ElementKind::kParameter, "L"},
                                          Item(m, "parameters", "{name: L, value: spare}"));
  EXPECT_FALSE(later.ok());
  EXPECT_NE(later.error.find("spare"), std::string::npos) << later.error;
  EXPECT_EQ(WriteModelText(later.model), WriteModelText(m));
}

TEST(ReplaceElementTest, AParameterRenameIsRefusedWhileExpressionsUseIt) {
  const Model m = Read(kChain);
  const EditResult used = ReplaceElement(m, {ElementKind::kParameter, "L"},
                                         Item(m, "parameters", "{name: Len, value: 2*h}"));
  EXPECT_FALSE(used.ok());
  EXPECT_NE(used.error.find("crank_length"), std::string::npos) << used.error;
  EXPECT_EQ(WriteModelText(used.model), WriteModelText(m));
  const EditResult taken = ReplaceElement(m, {ElementKind::kParameter, "spare"},
                                          Item(m, "parameters", "{name: h, value: 7}"));
  EXPECT_FALSE(taken.ok());
  EXPECT_NE(taken.error.find("exists already"), std::string::npos) << taken.error;
  const EditResult free = ReplaceElement(m, {ElementKind::kParameter, "spare"},
                                         Item(m, "parameters", "{name: extra, value: 8}"));
  ASSERT_TRUE(free.ok()) << free.error;
  EXPECT_EQ(free.model.parameters[2].name, "extra");
  EXPECT_EQ(free.model.parameters[2].value.value, 8);
  ExpectUndoneByOldText(m, free, {ElementKind::kParameter, "spare"},
                        {ElementKind::kParameter, "extra"}, "parameters");
}

TEST(ReplaceElementTest, AGroupKeepsItsPlaceAndItsConnectionsFollowItsName) {
  const Model m = Read(kChain);
  const EditResult r = ReplaceElement(m, {ElementKind::kGroup, "rod"},
                                      Item(m, "groups",
                                           "{name: link, unknowns: [C, D], equations: [rod_length, "
                                           "tail_length]}"));
  // D and tail_length belong to group tail: refused, naming the owner.
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("'tail'"), std::string::npos) << r.error;
  EXPECT_EQ(WriteModelText(r.model), WriteModelText(m));

  const EditResult renamed =
      ReplaceElement(m, {ElementKind::kGroup, "rod"},
                     Item(m, "groups", "{name: link, unknowns: [C], equations: [rod_length]}"));
  ASSERT_TRUE(renamed.ok()) << renamed.error;
  EXPECT_EQ(renamed.model.groups[1].name, "link");
  EXPECT_EQ(renamed.model.connections[0].to, "link");
  EXPECT_EQ(renamed.model.connections[1].from, "link");
  ExpectUndoneByOldText(m, renamed, {ElementKind::kGroup, "rod"}, {ElementKind::kGroup, "link"},
                        "groups");

  // Members move between the group's lists as written: crank gives up turn.
  const EditResult fewer =
      ReplaceElement(m, {ElementKind::kGroup, "crank"},
                     Item(m, "groups", "{name: crank, unknowns: [B], equations: [crank_length]}"));
  ASSERT_TRUE(fewer.ok()) << fewer.error;
  EXPECT_EQ(fewer.model.groups[0].equations, (std::vector<std::string>{"crank_length"}));
  EXPECT_EQ(fewer.model.groups.size(), 3u);

  const EditResult unknown = ReplaceElement(
      m, {ElementKind::kGroup, "crank"},
      Item(m, "groups", "{name: crank, unknowns: [B, Nowhere], equations: [crank_length]}"));
  EXPECT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error.find("Nowhere"), std::string::npos) << unknown.error;
  const EditResult collision = ReplaceElement(
      m, {ElementKind::kGroup, "crank"},
      Item(m, "groups", "{name: tail, unknowns: [B], equations: [crank_length, turn]}"));
  EXPECT_FALSE(collision.ok());
  EXPECT_NE(collision.error.find("exists already"), std::string::npos) << collision.error;
  EXPECT_EQ(WriteModelText(collision.model), WriteModelText(m));
}

TEST(ReplaceElementTest, AConnectionKeepsItsPlaceAndIsCheckedAsAnAddedOne) {
  const Model m = Read(kChain);
  const ElementRef first{ElementKind::kConnection, ConnectionName("crank", "rod")};
  EXPECT_EQ(ElementItemText(m, first), "{from: crank, to: rod}");
  const EditResult r = ReplaceElement(m, first, Item(m, "connections", "{from: crank, to: tail}"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.summary, "edit connection crank -> rod to crank -> tail");
  ASSERT_EQ(r.model.connections.size(), 2u);
  EXPECT_EQ(r.model.connections[0].from, "crank");
  EXPECT_EQ(r.model.connections[0].to, "tail");
  ExpectUndoneByOldText(m, r, first, {ElementKind::kConnection, ConnectionName("crank", "tail")},
                        "connections");

  const ElementRef second{ElementKind::kConnection, ConnectionName("rod", "tail")};
  const EditResult cycle =
      ReplaceElement(m, second, Item(m, "connections", "{from: rod, to: crank}"));
  EXPECT_FALSE(cycle.ok());
  EXPECT_NE(cycle.error.find("cycle"), std::string::npos) << cycle.error;
  const EditResult nowhere =
      ReplaceElement(m, second, Item(m, "connections", "{from: rod, to: nowhere}"));
  EXPECT_FALSE(nowhere.ok());
  EXPECT_NE(nowhere.error.find("'nowhere'"), std::string::npos) << nowhere.error;
  const EditResult twice =
      ReplaceElement(m, second, Item(m, "connections", "{from: crank, to: rod}"));
  EXPECT_FALSE(twice.ok());
  EXPECT_NE(twice.error.find("exists already"), std::string::npos) << twice.error;
  EXPECT_EQ(WriteModelText(twice.model), WriteModelText(m));
  EXPECT_FALSE(ReplaceElement(m, {ElementKind::kConnection, "tail -> crank"},
                              Item(m, "connections", "{from: tail, to: crank}"))
                   .ok());
}

}  // namespace
}  // namespace gesim::model::edit
