#include "gesim/model/replace_element.h"

#include <gtest/gtest.h>

#include "gesim/model/model_reader.h"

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

}  // namespace
}  // namespace gesim::model::edit
