#include "gesim/model/edit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <clocale>
#include <string>

#include "gesim/core/comma_locale_testing.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"
#include "gesim/model/model_writer.h"

namespace gesim::model::edit {
namespace {

using fixture::kFourBar;

Model Read(const std::string& text) {
  ReadResult r = ReadModelText(text);
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics[0].message);
  return r.model;
}

// Written and read again, as the studio saves and opens a file.
Model RoundTrip(const Model& m) { return Read(WriteModelText(m)); }

TEST(EditTest, RemovingAndAddingBackRoundTripsThroughTheFile) {
  const Model original = Read(kFourBar);
  // The dyad without its output, rocker and C, then all three back.
  EditResult r = RemoveElement(original, {ElementKind::kOutput, "Cx"});
  ASSERT_TRUE(r.ok()) << r.error;
  r = RemoveElement(r.model, {ElementKind::kConstraint, "rocker"});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.summary, "remove constraint rocker");
  EditResult refused = RemoveElement(RoundTrip(r.model), {ElementKind::kPoint, "C"});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error,
            "cannot remove point 'C': it is used by constraint coupler; remove or change those "
            "first");
  r = RemoveElement(RoundTrip(r.model), {ElementKind::kConstraint, "coupler"});
  ASSERT_TRUE(r.ok()) << r.error;
  r = RemoveElement(RoundTrip(r.model), {ElementKind::kPoint, "C"});
  ASSERT_TRUE(r.ok()) << r.error;
  const Model without = RoundTrip(r.model);
  EXPECT_EQ(without.FindPoint("C"), nullptr);
  EXPECT_EQ(without.FindGroup("dyad")->unknowns.size(), 0u);  // its place in the group went

  r = AddPoint(without, *original.FindPoint("C"), "dyad");
  ASSERT_TRUE(r.ok()) << r.error;
  r = AddConstraint(RoundTrip(r.model), *original.FindConstraint("coupler"), "dyad");
  ASSERT_TRUE(r.ok()) << r.error;
  r = AddConstraint(RoundTrip(r.model), *original.FindConstraint("rocker"), "dyad");
  ASSERT_TRUE(r.ok()) << r.error;
  r = AddOutput(RoundTrip(r.model), original.outputs[0]);
  ASSERT_TRUE(r.ok()) << r.error;
  // Back where it started: the same file, and a model the checker accepts.
  EXPECT_EQ(WriteModelText(RoundTrip(r.model)), WriteModelText(original));
  EXPECT_TRUE(CheckStructure(RoundTrip(r.model)).empty());
}

TEST(EditTest, RefusalsLeaveTheModelUnchanged) {
  const Model m = Read(kFourBar);
  Point again;
  again.name = "B";
  again.at = {Scalar(1.0), Scalar(2.0)};
  EditResult r = AddPoint(m, again);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("the name is taken"), std::string::npos) << r.error;
  EXPECT_EQ(WriteModelText(r.model), WriteModelText(m));

  Constraint dangling = *m.FindConstraint("crank");
  dangling.name = "crank2";
  dangling.points = {"A", "Z"};
  r = AddConstraint(m, dangling);
  EXPECT_EQ(r.error,
            "constraint 'crank2' uses 'Z', which is not a point of the model; add it first");

  r = AddConnection(m, "dyad", "input");
  EXPECT_NE(r.error.find("would close a cycle"), std::string::npos) << r.error;

  Parameter reserved;
  reserved.name = "pi";
  EXPECT_FALSE(AddParameter(m, reserved).ok());
  EXPECT_FALSE(RemoveElement(m, {ElementKind::kParameter, "L2"}).ok());  // coupler's length
  EXPECT_EQ(UsersOf(m, {ElementKind::kParameter, "L2"}),
            std::vector<std::string>{"coupler"});  // as the reader names it
}

TEST(EditTest, RenamingUpdatesEveryReferenceAndRoundTrips) {
  const Model original = Read(kFourBar);
  EditResult r = RenameElement(original, {ElementKind::kPoint, "B"}, "B1");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.summary, "rename point B to B1");
  Model renamed = RoundTrip(r.model);
  EXPECT_EQ(renamed.FindConstraint("crank")->points, (std::vector<std::string>{"A", "B1"}));
  EXPECT_EQ(renamed.FindConstraint("coupler")->points, (std::vector<std::string>{"B1", "C"}));
  EXPECT_EQ(renamed.FindDriver("phi")->b.to, "B1");
  EXPECT_EQ(renamed.FindGroup("input")->unknowns, std::vector<std::string>{"B1"});
  EXPECT_TRUE(UsersOf(renamed, {ElementKind::kPoint, "B"}).empty());
  EXPECT_TRUE(CheckStructure(renamed).empty());

  r = RenameElement(renamed, {ElementKind::kGroup, "input"}, "crank_group");
  ASSERT_TRUE(r.ok()) << r.error;
  r = RenameElement(RoundTrip(r.model), {ElementKind::kConstraint, "rocker"}, "rocker2");
  ASSERT_TRUE(r.ok()) << r.error;
  renamed = RoundTrip(r.model);
  EXPECT_EQ(renamed.connections[0].from, "crank_group");
  EXPECT_EQ(renamed.FindGroup("dyad")->equations, (std::vector<std::string>{"coupler", "rocker2"}));
  EXPECT_TRUE(CheckStructure(renamed).empty());

  // And back: the same file as before.
  r = RenameElement(renamed, {ElementKind::kConstraint, "rocker2"}, "rocker");
  r = RenameElement(r.model, {ElementKind::kGroup, "crank_group"}, "input");
  r = RenameElement(r.model, {ElementKind::kPoint, "B1"}, "B");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(WriteModelText(r.model), WriteModelText(original));
}

TEST(EditTest, RenamingRefusesATakenNameAndAUsedParameter) {
  const Model m = Read(kFourBar);
  EXPECT_NE(RenameElement(m, {ElementKind::kPoint, "B"}, "ex").error.find("is taken"),
            std::string::npos);
  EXPECT_NE(RenameElement(m, {ElementKind::kDriver, "phi"}, "crank").error.find("is taken"),
            std::string::npos);
  EXPECT_FALSE(RenameElement(m, {ElementKind::kPoint, "nope"}, "B2").ok());
  EXPECT_EQ(RenameElement(m, {ElementKind::kParameter, "L2"}, "L5").error,
            "cannot rename parameter 'L2': it is used by coupler (expressions keep "
            "their text); change those first");
  Parameter unused;
  unused.name = "spare";
  unused.value = Scalar(2.0);
  EditResult r = AddParameter(m, unused);
  r = RenameElement(r.model, {ElementKind::kParameter, "spare"}, "L9");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(RoundTrip(r.model).parameters.back().name, "L9");
  EXPECT_FALSE(RenameElement(m, {ElementKind::kParameter, "L1"}, "sin").ok());
}

// The checker and the edits use one list of references: every reference the checker reports
// as unknown, once its point is gone, is one References() lists, and no other.
TEST(EditTest, ReferencesAreWhatTheCheckerChecks) {
  const Model m = Read(kFourBar);
  EXPECT_EQ(References(m, {ElementKind::kDriver, "phi"}).size(), 3u);  // a: ex, b: [A, B]
  for (const char* gone : {"A", "B", "C", "ex"}) {
    Model broken = m;
    std::erase_if(broken.points, [&](const Point& p) { return p.name == gone; });
    std::erase_if(broken.vectors, [&](const Vector& v) { return v.name == gone; });
    size_t expected = 0;
    for (const auto& c : m.constraints) {
      for (const Reference& r : References(c)) expected += r.name == gone;
    }
    for (const auto& d : m.drivers) {
      for (const Reference& r : References(d)) expected += r.name == gone;
    }
    for (const auto& o : m.outputs) {
      for (const Reference& r : References(o)) expected += r.name == gone;
    }
    size_t reported = 0;
    for (const Diagnostic& d : CheckStructure(broken)) {
      reported += d.message.find("names an unknown") != std::string::npos &&
                  d.message.find("'" + std::string(gone) + "'") != std::string::npos;
    }
    EXPECT_GT(expected, 0u) << gone;
    EXPECT_EQ(reported, expected) << gone;
  }
}

TEST(EditTest, AnEditedNumberIsWrittenWithAPointUnderACommaLocale) {
  const gesim::testing::CommaDecimalLocale locale;
  ASSERT_TRUE(locale.ok()) << locale.why();
  Parameter half;
  half.name = "half";
  half.value = Scalar(0.5);
  const EditResult r = AddParameter(Read(kFourBar), half);
  ASSERT_TRUE(r.ok()) << r.error;
  const std::string text = WriteModelText(r.model);
  EXPECT_NE(text.find("{name: half, value: 0.5}"), std::string::npos) << text;
  EXPECT_EQ(text.find("0,5"), std::string::npos) << text;
  EXPECT_EQ(Read(text).parameters.back().value.value, 0.5);
}

}  // namespace
}  // namespace gesim::model::edit
