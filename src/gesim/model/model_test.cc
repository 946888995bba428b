#include "gesim/model/model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gesim::model {
namespace {

Constraint Make(Constraint::Kind kind) {
  Constraint c;
  c.kind = kind;
  return c;
}

TEST(ModelTest, FindReturnsTheElementOrNull) {
  Model m;
  m.points.push_back({"A", {0.0, 0.0}, true, {}});
  m.vectors.push_back({"u", {1.0, 0.0}, false, {}});
  m.constraints.push_back(Make(Constraint::Kind::kUnit));
  m.constraints.back().name = "uu";
  Driver d;
  d.name = "phi";
  m.drivers.push_back(d);
  Group g;
  g.name = "g";
  g.unknowns = {"u"};
  g.equations = {"uu"};
  m.groups.push_back(g);
  EXPECT_EQ(m.FindPoint("A"), &m.points[0]);
  EXPECT_EQ(m.FindPoint("u"), nullptr);  // vectors are not points
  EXPECT_EQ(m.FindVector("u"), &m.vectors[0]);
  EXPECT_EQ(m.FindConstraint("uu"), &m.constraints[0]);
  EXPECT_EQ(m.FindDriver("phi"), &m.drivers[0]);
  EXPECT_EQ(m.FindGroup("g"), &m.groups[0]);
  EXPECT_EQ(m.FindGroup("h"), nullptr);
}

TEST(ModelTest, EquationCountsFollowTheDocumentedEquations) {
  using K = Constraint::Kind;
  EXPECT_EQ(EquationCount(Make(K::kDistance), 3), 1);
  EXPECT_EQ(EquationCount(Make(K::kUnit), 2), 1);
  EXPECT_EQ(EquationCount(Make(K::kDot), 3), 1);
  EXPECT_EQ(EquationCount(Make(K::kLinear), 2), 2);
  EXPECT_EQ(EquationCount(Make(K::kLinear), 3), 3);
  EXPECT_EQ(EquationCount(Make(K::kSpherical), 3), 3);
  EXPECT_EQ(EquationCount(Make(K::kRevolute), 2), 2);  // the shared point only
  EXPECT_EQ(EquationCount(Make(K::kRevolute), 3), 6);  // point and axis
  EXPECT_EQ(EquationCount(Make(K::kUniversal), 3), 4);
  Constraint cyl = Make(K::kCylindrical);
  cyl.vectors = {"u1", "u2"};
  EXPECT_EQ(EquationCount(cyl, 3), 5);  // 3 (u1 = u2) + 2 normals
  EXPECT_EQ(EquationCount(cyl, 2), 3);  // 2 (u1 = u2) + 1 normal
  cyl.vectors = {"u", "u"};
  EXPECT_EQ(EquationCount(cyl, 3), 2);  // shared axis vector: the normals only
  Constraint pri = Make(K::kPrismatic);
  pri.vectors = {"u1", "u2"};
  EXPECT_EQ(EquationCount(pri, 3), 6);
  pri.vectors = {"u", "u"};
  EXPECT_EQ(EquationCount(pri, 3), 3);
  Driver d;
  for (Driver::Kind k :
       {Driver::Kind::kCoordinate, Driver::Kind::kDistance, Driver::Kind::kAngle}) {
    d.kind = k;
    EXPECT_EQ(EquationCount(d, 3), 1);
  }
  d.kind = Driver::Kind::kOrientation;
  EXPECT_EQ(EquationCount(d, 3), 3);
}

Model Sample() {
  Model m;
  m.name = "m";
  m.dimension = 2;
  m.parameters.push_back({"L1", Scalar(2.0, "2"), {3, 5}});
  m.points.push_back({"A", {Scalar(0.0), Scalar(1.0, "L1/2")}, true, {4, 3}});
  Constraint c = Make(Constraint::Kind::kDistance);
  c.name = "c";
  c.points = {"A", "B"};
  c.length = 2.0;
  m.constraints.push_back(c);
  return m;
}

TEST(ModelTest, SameModelIgnoresLocationsAndSpelling) {
  Model a = Sample();
  Model b = Sample();
  b.parameters[0].where = {};
  b.parameters[0].value.text.clear();
  b.points[0].at[1].text = "0.5*L1";
  b.points[0].where = {9, 9};
  EXPECT_TRUE(SameModel(a, b));
}

TEST(ModelTest, SameModelSeesEveryDifferenceInValuesAndNames) {
  Model a = Sample();
  Model b = Sample();
  b.points[0].at[1].value = std::nextafter(1.0, 2.0);  // exact comparison: one ulp differs
  EXPECT_FALSE(SameModel(a, b));
  b = Sample();
  b.constraints[0].points[1] = "C";
  EXPECT_FALSE(SameModel(a, b));
  b = Sample();
  b.settings.max_iterations = 3;
  EXPECT_FALSE(SameModel(a, b));
  b = Sample();
  b.description = "x";
  EXPECT_FALSE(SameModel(a, b));
  b = Sample();
  b.points[0].fixed = false;
  EXPECT_FALSE(SameModel(a, b));
}

TEST(ModelTest, SameModelTreatsNanAsEqualToItself) {
  Model a = Sample();
  a.constraints[0].length = std::numeric_limits<double>::quiet_NaN();
  Model b = a;
  EXPECT_TRUE(SameModel(a, b));
  b.constraints[0].length = 1.0;
  EXPECT_FALSE(SameModel(a, b));
}

TEST(ModelTest, SameModelComparesScenarioScriptsAndConfigButNotWhetherTheFileHadThem) {
  Model a;
  Model b;
  b.has_scripts = true;  // an empty `scripts:` section means the defaults
  b.has_config = true;
  EXPECT_TRUE(SameModel(a, b));
  b.scenario.emplace();  // a synthetic model is another model, even with the defaults
  EXPECT_FALSE(SameModel(a, b));
  a.scenario.emplace();
  EXPECT_TRUE(SameModel(a, b));
  b.scenario->key_where["dimT"] = {4, 3};
  EXPECT_TRUE(SameModel(a, b));
  b.scenario->routines = {"solve"};
  EXPECT_FALSE(SameModel(a, b));
  b = a;
  b.scripts.threads = {{1, 2}};
  EXPECT_FALSE(SameModel(a, b));
  b = a;
  b.config.gpu_interface = "host-solve";
  EXPECT_FALSE(SameModel(a, b));
  Group g;
  g.name = "T";
  a.groups.push_back(g);
  g.size = 12;
  b = a;
  b.groups[0] = g;
  EXPECT_FALSE(SameModel(a, b));
}

TEST(ModelTest, SameModelUpToOrderIgnoresTheOrderOfElementsAndMembersOnly) {
  Model a;
  a.points.push_back({"A", {0.0, 0.0, 0.0}, true, {}});
  a.points.push_back({"B", {1.0, 0.0, 0.0}, false, {}});
  a.vectors.push_back({"u", {1.0, 0.0, 0.0}, false, {}});
  Constraint ab = Make(Constraint::Kind::kDistance);
  ab.name = "AB";
  ab.points = {"A", "B"};
  ab.length = 1.0;
  Constraint uu = Make(Constraint::Kind::kUnit);
  uu.name = "uu";
  uu.vectors = {"u"};
  a.constraints = {ab, uu};
  Group g1;
  g1.name = "g1";
  g1.unknowns = {"B", "u"};
  g1.equations = {"AB", "uu"};
  Group g2;
  g2.name = "g2";
  a.groups = {g1, g2};
  a.connections.push_back({"g1", "g2", {}});
  a.parameters.push_back({"L", 1.0, {}});
  a.parameters.push_back({"M", 2.0, {}});

  Model b = a;
  std::reverse(b.points.begin(), b.points.end());
  std::reverse(b.constraints.begin(), b.constraints.end());
  std::reverse(b.groups.begin(), b.groups.end());
  std::reverse(b.parameters.begin(), b.parameters.end());
  std::reverse(b.groups[1].unknowns.begin(), b.groups[1].unknowns.end());
  EXPECT_FALSE(SameModel(a, b));
  EXPECT_TRUE(SameModelUpToOrder(a, b));

  // The order inside an element still counts (a distance's points), and so do the values.
  Model c = b;
  std::reverse(c.constraints[1].points.begin(), c.constraints[1].points.end());
  ASSERT_EQ(c.constraints[1].name, "AB");
  EXPECT_FALSE(SameModelUpToOrder(a, c));
  Model d = b;
  d.points[0].at[0] = 2.0;
  EXPECT_FALSE(SameModelUpToOrder(a, d));
  // A member moved to another group is a different model.
  Model e = a;
  e.groups[0].unknowns.pop_back();
  e.groups[1].unknowns.push_back("u");
  EXPECT_FALSE(SameModelUpToOrder(a, e));
  Model f = a;
  f.connections[0] = {"g2", "g1", {}};
  EXPECT_FALSE(SameModelUpToOrder(a, f));
}

}  // namespace
}  // namespace gesim::model
