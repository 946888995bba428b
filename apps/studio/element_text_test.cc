#include "element_text.h"

#include <gtest/gtest.h>

#include "gesim/core/comma_locale_testing.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace gesim::studio {
namespace {

TEST(ElementText, EveryTemplateReadsAsItsKind) {
  // A planar model with what the templates use and do not add themselves: A and g2 (B comes
  // with the point template, g1 with the group template, in the order of kAllElementKinds).
  model::Model m;
  m.dimension = 2;
  m = AddPoint(m, {"A", {0.0, 0.0}, true, {}}).model;
  model::Group g;
  g.name = "g2";
  m = AddGroup(m, g).model;
  for (ElementKind kind : kAllElementKinds) {
    const std::string text = ElementTemplate(kind, m.dimension);
    const ActionResult r = AddElementText(m, kind, text);
    EXPECT_TRUE(r.ok()) << ToString(kind) << ": " << r.error;
    if (r.ok()) m = r.model;
  }
  EXPECT_EQ(m.parameters.size(), 1u);
  EXPECT_EQ(m.points.size(), 2u);
  EXPECT_EQ(m.vectors.size(), 1u);
  EXPECT_EQ(m.constraints.size(), 1u);
  EXPECT_EQ(m.drivers.size(), 1u);
  EXPECT_EQ(m.groups.size(), 2u);
  EXPECT_EQ(m.connections.size(), 1u);
  EXPECT_EQ(m.outputs.size(), 1u);
}

TEST(ElementText, ExpressionsSeeTheModelsParametersAndKeepTheirText) {
  model::Model m;
  m = AddParameter(m, {"L", 0.25, {}}).model;
  const ActionResult r = AddElementText(m, ElementKind::kPoint, "{name: P, at: [\"2*L\", 0, 1]}");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.model.FindPoint("P")->at[0].value, 0.5);
  EXPECT_EQ(r.model.FindPoint("P")->at[0].text, "2*L");
  const ActionResult p = AddElementText(m, ElementKind::kParameter, "{name: M, value: \"L + 1\"}");
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.model.parameters.back().value.value, 1.25);
}

// The studio runs under the user's locale (Qt calls setlocale(LC_ALL, "")): under de_DE an edit
// must still write 0.5, never 0,5, and read it back as 0.5.
TEST(ElementText, AnEditUnderACommaLocaleRoundTripsItsNumbers) {
  const gesim::testing::CommaDecimalLocale locale;
  ASSERT_TRUE(locale.ok()) << locale.why();
  model::Model m;
  ActionResult r = AddElementText(m, ElementKind::kParameter, "{name: h, value: 0.5}");
  ASSERT_TRUE(r.ok()) << r.error;
  r = AddElementText(r.model, ElementKind::kPoint, "{name: P, at: [0.25, h, 1.5]}");
  ASSERT_TRUE(r.ok()) << r.error;
  const std::string text = model::WriteModelText(r.model);
  EXPECT_NE(text.find("{name: h, value: 0.5}"), std::string::npos) << text;
  EXPECT_NE(text.find("[0.25, h, 1.5]"), std::string::npos) << text;
  for (const char* comma : {"0,5", "0,25", "1,5"}) EXPECT_EQ(text.find(comma), std::string::npos);
  const model::ReadResult back = model::ReadModelText(text);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.model.parameters[0].value.value, 0.5);
  EXPECT_EQ(back.model.FindPoint("P")->at[1].value, 0.5);
  EXPECT_EQ(model::WriteModelText(back.model), text);
}

TEST(ElementText, TextThatDoesNotReadIsRefusedWithTheReadersMessage) {
  const model::Model m = mechanisms::MakeMechanism("stewart");
  const ActionResult typo = AddElementText(m, ElementKind::kConstraint,
                                           "{name: X, kind: distance, points: [A1, B1], "
                                           "lenght: 1}");
  EXPECT_FALSE(typo.ok());
  EXPECT_NE(typo.error.find("lenght"), std::string::npos) << typo.error;
  EXPECT_FALSE(AddElementText(m, ElementKind::kPoint, "{name: P, at: [1, 2").ok());
  EXPECT_FALSE(AddElementText(m, ElementKind::kPoint, "{name: P, at: [\"2*nope\", 0, 0]}").ok());
  // A refusal leaves the model as it was.
  EXPECT_EQ(model::WriteModelText(typo.model), model::WriteModelText(m));
}

}  // namespace
}  // namespace gesim::studio
