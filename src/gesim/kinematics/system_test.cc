#include "gesim/kinematics/system.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/kinematics/system_data.h"
#include "gesim/kinematics/test_models.h"

namespace gesim::kinematics {
namespace {

using testing::Diff;
using testing::MakeGroup;
using testing::MakePoint;
using testing::Vec;

// Phi_e(q, t) from the compiled terms (q without the sentinel).
double Evaluate(const SystemData& d, const std::string& equation, std::vector<double> q, double t) {
  q.push_back(1.0);
  std::vector<Jet> slots(d.slots.size());
  d.EvaluateSlots(t, slots.data());
  for (size_t e = 0; e < d.equations.size(); ++e) {
    if (d.equations[e].name != equation) continue;
    double phi = 0.0;
    for (const RawTerm& term : d.equation_terms[e]) {
      phi += RawTermValue(term, slots[term.slot].value, q.data());
    }
    return phi;
  }
  ADD_FAILURE() << "no equation " << equation;
  return NAN;
}

int ExpectModelErrorLine(const model::Model& m, const std::string& fragment) {
  try {
    System::Compile(m, "model.yaml");
    ADD_FAILURE() << "compiled a model that should fail with: " << fragment;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "model.yaml");
    return e.line();
  }
  return -1;
}

TEST(System, NamesCoordinatesAndEquations) {
  const System s = System::Compile(testing::SliderCrank());
  EXPECT_EQ(s.name(), "slider-crank");
  EXPECT_EQ(s.dimension(), 2);
  std::vector<std::string> names;
  for (const auto& c : s.coordinates()) names.push_back(c.name);
  const std::vector<std::string> expected = {"A.x", "A.y",  "B.x",  "B.y", "C.x",
                                             "C.y", "ex.x", "ex.y", "n.x", "n.y"};
  EXPECT_EQ(names, expected);
  EXPECT_TRUE(s.coordinates()[s.FindCoordinate("A.y")].fixed);
  EXPECT_FALSE(s.coordinates()[s.FindCoordinate("C.x")].fixed);
  EXPECT_EQ(s.coordinates()[s.FindCoordinate("C.y")].element, "C");
  EXPECT_EQ(s.coordinates()[s.FindCoordinate("C.y")].axis, 1);
  EXPECT_EQ(s.FindCoordinate("C.z"), -1);
  ASSERT_EQ(s.equations().size(), 4u);
  EXPECT_EQ(s.equations()[0].name, "crank");
  EXPECT_EQ(s.equations()[0].line, 20);
  EXPECT_FALSE(s.equations()[0].is_driver);
  EXPECT_EQ(s.equations()[3].name, "phi");
  EXPECT_TRUE(s.equations()[3].is_driver);
  EXPECT_EQ(s.output_count(), 3);
  EXPECT_EQ(s.output_name(0), "piston");
}

TEST(System, VectorEquationsAreNumberedFromZero) {
  const System s = System::Compile(testing::SpatialBody());
  std::vector<std::string> names;
  for (const auto& e : s.equations()) {
    if (e.element == "tool_on_body" || e.element == "attitude") names.push_back(e.name);
  }
  const std::vector<std::string> expected = {"tool_on_body[0]", "tool_on_body[1]",
                                             "tool_on_body[2]", "attitude[0]",
                                             "attitude[1]",     "attitude[2]"};
  EXPECT_EQ(names, expected);
}

TEST(System, GroupsOfTheSliderCrank) {
  const System s = System::Compile(testing::SliderCrank());
  ASSERT_EQ(s.groups().size(), 2u);
  const GroupInfo& crank = s.groups()[0];
  const GroupInfo& rod = s.groups()[1];
  EXPECT_EQ(crank.name, "crank");
  EXPECT_TRUE(crank.terminal);
  EXPECT_EQ(crank.level, 0);
  EXPECT_EQ(crank.line, 40);
  EXPECT_EQ(rod.name, "rod");
  EXPECT_EQ(rod.predecessors, std::vector<int>{0});
  EXPECT_EQ(rod.level, 1);
  EXPECT_FALSE(rod.terminal);
  EXPECT_EQ(rod.unknowns, (std::vector<int>{s.FindCoordinate("C.x"), s.FindCoordinate("C.y")}));
  // Patterns: the crank's 2 x 2 is full; the slider row of the rod uses C.y only.
  EXPECT_EQ(s.data().group_data[0].pattern.nonzeros(), 4);
  const auto& p = s.data().group_data[1].pattern;
  EXPECT_EQ(p.nonzeros(), 3);
  EXPECT_EQ(p.Find(1, 0), -1);  // d slider / d C.x
  EXPECT_GE(p.Find(1, 1), 0);
}

TEST(System, TopologicalOrderAndLevelsOfADiamond) {
  // Groups written in the order d, b, c, a; connections a->b, a->c, b->d, c->d.
  model::Model m;
  m.dimension = 2;
  for (const char* n : {"a", "b", "c", "d"}) {
    m.points.push_back(MakePoint(std::string("P") + n, {0.0, 0.0}, false));
  }
  m.drivers.push_back(testing::CoordinateDriver("a", "Pa", 0, testing::Linear(1, 0)));
  m.drivers.push_back(testing::CoordinateDriver("a2", "Pa", 1, testing::Linear(2, 0)));
  for (const char* n : {"b", "c"}) {
    model::Constraint lin;
    lin.name = n;
    lin.kind = model::Constraint::Kind::kLinear;
    lin.target = std::string("P") + n;
    lin.base = "Pa";
    m.constraints.push_back(lin);
  }
  model::Constraint lin;
  lin.name = "d";
  lin.kind = model::Constraint::Kind::kLinear;
  lin.target = "Pd";
  lin.base = "Pb";
  lin.coefficients = {1.0};
  lin.terms = {Diff("Pa", "Pc")};
  m.constraints.push_back(lin);
  m.groups.push_back(MakeGroup("d", {"Pd"}, {"d"}));
  m.groups.push_back(MakeGroup("b", {"Pb"}, {"b"}));
  m.groups.push_back(MakeGroup("c", {"Pc"}, {"c"}));
  m.groups.push_back(MakeGroup("a", {"Pa"}, {"a", "a2"}));
  m.connections = {{"a", "b", {}}, {"a", "c", {}}, {"b", "d", {}}, {"c", "d", {}}};
  const System s = System::Compile(m);
  std::vector<std::string> order;
  for (const auto& g : s.groups()) order.push_back(g.name);
  EXPECT_EQ(order, (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(s.levels(), (std::vector<std::vector<int>>{{0}, {1, 2}, {3}}));
  EXPECT_EQ(s.groups()[3].predecessors, (std::vector<int>{1, 2}));
  EXPECT_TRUE(s.groups()[0].terminal);
}

TEST(System, AutomaticGroupsWithoutGroups) {
  testing::SliderCrankParameters p;
  p.grouped = false;
  const System s = System::Compile(testing::SliderCrank(p));
  // The crank {B} from its length and angle, then the rod {C} from the rod and the slider.
  ASSERT_EQ(s.groups().size(), 2u);
  EXPECT_EQ(s.groups()[0].name, "B");
  EXPECT_EQ(s.groups()[1].name, "C");
  EXPECT_EQ(s.groups()[1].predecessors, (std::vector<int>{0}));
  EXPECT_TRUE(s.groups()[0].terminal);
  EXPECT_FALSE(s.groups()[1].terminal);
}

TEST(System, OneExplicitGlobalGroup) {
  testing::SliderCrankParameters p;
  p.grouped = false;
  const System s = System::Compile(testing::OneGroup(testing::SliderCrank(p)));
  ASSERT_EQ(s.groups().size(), 1u);
  EXPECT_EQ(s.groups()[0].name, "global");
  EXPECT_EQ(s.groups()[0].unknowns.size(), 4u);
  EXPECT_EQ(s.groups()[0].equations.size(), 4u);
  EXPECT_TRUE(s.groups()[0].terminal);
}

// Every element kind against its equation written out by hand, at random coordinates.
TEST(System, EquationsOfEveryConstraintKind) {
  model::Model m;
  m.dimension = 3;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<std::string> points = {"P0", "P1", "P2"};
  const std::vector<std::string> vectors = {"v0", "v1", "n1", "n2", "l0", "l1"};
  for (const auto& n : points) m.points.push_back(MakePoint(n, {0, 0, 0}, false));
  for (const auto& n : vectors) m.vectors.push_back(MakePoint(n, {0, 0, 0}, false));
  m.points.push_back(MakePoint("F", {0.3, -0.2, 0.5}, true));  // fixed: folded into constants
  using K = model::Constraint::Kind;
  auto add = [&](const std::string& name, K kind) -> model::Constraint& {
    model::Constraint c;
    c.name = name;
    c.kind = kind;
    m.constraints.push_back(c);
    return m.constraints.back();
  };
  add("sph", K::kSpherical).points = {"P0", "P1"};
  auto& rev = add("rev", K::kRevolute);
  rev.points = {"P0", "P1"};
  rev.vectors = {"v0", "v1"};
  auto& uni = add("uni", K::kUniversal);
  uni.points = {"P0", "F"};
  uni.vectors = {"v0", "v1"};
  auto& cyl = add("cyl", K::kCylindrical);
  cyl.points = {"P0", "P1"};
  cyl.vectors = {"v0", "v1"};
  cyl.normals = {"n1", "n2"};
  auto& shared = add("cyl_shared", K::kCylindrical);
  shared.points = {"P0", "P2"};
  shared.vectors = {"v0", "v0"};
  shared.normals = {"n1", "n2"};
  auto& pri = add("pri", K::kPrismatic);
  pri.points = {"P0", "P1"};
  pri.vectors = {"v0", "v0"};
  pri.normals = {"n1", "n2"};
  pri.lock = {"l0", "l1"};
  auto& lin = add("lin", K::kLinear);
  lin.target = "P2";
  lin.base = "P0";
  lin.coefficients = {0.5, -2.0};
  lin.terms = {Vec("v0"), Diff("F", "P1")};
  auto& linv = add("linv", K::kLinear);
  linv.target = "v1";
  linv.coefficients = {3.0};
  linv.terms = {Vec("n1")};
  auto& dot = add("dot", K::kDot);
  dot.a = Diff("P0", "F");
  dot.b = Vec("n2");
  dot.value = 0.25;
  auto& dist = add("dist", K::kDistance);
  dist.points = {"F", "P2"};
  dist.length = 1.5;
  add("unit", K::kUnit).vectors = {"l0"};
  const auto d = CompileEquations(m, "");
  std::vector<double> q(d->dimension);
  for (int c = 0; c < d->dimension; ++c) {
    q[c] = d->coordinates[c].fixed ? d->coordinates[c].initial : u(rng);
  }
  using V = std::array<double, 3>;
  auto x = [&](const std::string& name) {
    V r;
    for (int k = 0; k < 3; ++k) r[k] = q[d->coordinate_index.at(name + "." + "xyz"[k])];
    return r;
  };
  auto sub = [](V a, V b) { return V{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dotp = [](V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto phi = [&](const std::string& eq) { return Evaluate(*d, eq, q, 0.0); };
  const V p0 = x("P0"), p1 = x("P1"), p2 = x("P2"), f = x("F"), v0 = x("v0"), v1 = x("v1"),
          n1 = x("n1"), n2 = x("n2"), l0 = x("l0"), l1 = x("l1");
  const double tol = 1e-14;
  for (int k = 0; k < 3; ++k) {
    const std::string i = "[" + std::to_string(k) + "]";
    EXPECT_NEAR(phi("sph" + i), p0[k] - p1[k], tol);
    EXPECT_NEAR(phi("rev" + i), p0[k] - p1[k], tol);
    EXPECT_NEAR(phi("rev[" + std::to_string(k + 3) + "]"), v0[k] - v1[k], tol);
    EXPECT_NEAR(phi("uni" + i), p0[k] - f[k], tol);
    EXPECT_NEAR(phi("cyl" + i), v0[k] - v1[k], tol);
    EXPECT_NEAR(phi("lin" + i), p2[k] - p0[k] - 0.5 * v0[k] + 2.0 * (p1[k] - f[k]), tol);
    EXPECT_NEAR(phi("linv" + i), v1[k] - 3.0 * n1[k], tol);
  }
  EXPECT_NEAR(phi("uni[3]"), dotp(v0, v1), tol);
  EXPECT_NEAR(phi("cyl[3]"), dotp(sub(p1, p0), n1), tol);
  EXPECT_NEAR(phi("cyl[4]"), dotp(sub(p1, p0), n2), tol);
  EXPECT_NEAR(phi("cyl_shared[0]"), dotp(sub(p2, p0), n1), tol);
  EXPECT_NEAR(phi("cyl_shared[1]"), dotp(sub(p2, p0), n2), tol);
  EXPECT_NEAR(phi("pri[0]"), dotp(sub(p1, p0), n1), tol);
  EXPECT_NEAR(phi("pri[1]"), dotp(sub(p1, p0), n2), tol);
  EXPECT_NEAR(phi("pri[2]"), dotp(l0, l1), tol);
  EXPECT_NEAR(phi("dot"), dotp(sub(f, p0), n2) - 0.25, tol);
  EXPECT_NEAR(phi("dist"), dotp(sub(p2, f), sub(p2, f)) - 2.25, tol);
  EXPECT_NEAR(phi("unit"), dotp(l0, l0) - 1.0, tol);
  // Equation counts agree with model::EquationCount.
  for (const auto& c : m.constraints) {
    int count = 0;
    for (const auto& e : d->equations) count += e.element == c.name;
    EXPECT_EQ(count, model::EquationCount(c, 3)) << c.name;
  }
}

TEST(System, EquationsOfEveryDriverKind) {
  model::Model m;
  m.dimension = 3;
  m.points.push_back(MakePoint("A", {0.1, 0.2, 0.3}, false));
  m.points.push_back(MakePoint("B", {0.7, -0.4, 0.9}, false));
  for (const char* n : {"u", "v", "w", "a"}) m.vectors.push_back(MakePoint(n, {0, 0, 0}, false));
  m.vectors.push_back(MakePoint("axis", {0.0, 0.6, 0.8}, true));
  m.drivers.push_back(testing::CoordinateDriver("cx", "B", 2, testing::Linear(0.5, 2.0)));
  model::Driver dd;
  dd.name = "len";
  dd.kind = model::Driver::Kind::kDistance;
  dd.points = {"A", "B"};
  dd.law = testing::Linear(1.0, 0.5);
  m.drivers.push_back(dd);
  model::Driver ang;
  ang.name = "ang";
  ang.kind = model::Driver::Kind::kAngle;
  ang.a = Vec("a");
  ang.b = Diff("A", "B");
  ang.rotation_axis = "axis";
  ang.law = testing::Linear(0.3, 1.0);
  m.drivers.push_back(ang);
  model::Driver o;
  o.name = "ori";
  o.kind = model::Driver::Kind::kOrientation;
  o.vectors = {"u", "v", "w"};
  o.roll = testing::Linear(0.2, 0.0);
  o.pitch = testing::Linear(-0.4, 0.0);
  o.yaw = testing::Linear(1.1, 0.0);
  m.drivers.push_back(o);
  const auto d = CompileEquations(m, "");
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> un(-1.0, 1.0);
  std::vector<double> q(d->dimension);
  for (int c = 0; c < d->dimension; ++c) {
    q[c] = d->coordinates[c].fixed ? d->coordinates[c].initial : un(rng);
  }
  using V = std::array<double, 3>;
  auto x = [&](const std::string& name) {
    V r;
    for (int k = 0; k < 3; ++k) r[k] = q[d->coordinate_index.at(name + "." + "xyz"[k])];
    return r;
  };
  const double t = 0.4;
  auto phi = [&](const std::string& eq) { return Evaluate(*d, eq, q, t); };
  const V a = x("A"), b = x("B"), u = x("u"), v = x("v"), va = x("a"), n = x("axis");
  const V r = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  EXPECT_NEAR(phi("cx"), b[2] - (0.5 + 2.0 * t), 1e-14);
  const double len = 1.0 + 0.5 * t;
  EXPECT_NEAR(phi("len"), r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - len * len, 1e-14);
  const V cr = {va[1] * r[2] - va[2] * r[1], va[2] * r[0] - va[0] * r[2],
                va[0] * r[1] - va[1] * r[0]};
  const double f = 0.3 + t;
  EXPECT_NEAR(phi("ang"),
              std::cos(f) * (n[0] * cr[0] + n[1] * cr[1] + n[2] * cr[2]) -
                  std::sin(f) * (va[0] * r[0] + va[1] * r[1] + va[2] * r[2]),
              1e-14);
  // R = Rz(1.1) Ry(-0.4) Rx(0.2); its second and third columns.
  const double cz = std::cos(1.1), sz = std::sin(1.1), cy = std::cos(-0.4), sy = std::sin(-0.4),
               cx = std::cos(0.2), sx = std::sin(0.2);
  const V e2 = {cz * sy * sx - sz * cx, sz * sy * sx + cz * cx, cy * sx};
  const V e3 = {cz * sy * cx + sz * sx, sz * sy * cx - cz * sx, cy * cx};
  auto dotp = [](V p, V s) { return p[0] * s[0] + p[1] * s[1] + p[2] * s[2]; };
  EXPECT_NEAR(phi("ori[0]"), dotp(u, e2), 1e-14);
  EXPECT_NEAR(phi("ori[1]"), dotp(u, e3), 1e-14);
  EXPECT_NEAR(phi("ori[2]"), dotp(v, e3), 1e-14);
}

TEST(System, PlanarAngleDriverUsesTheZComponentOfTheCrossProduct) {
  const System s = System::Compile(testing::SliderCrank());
  // phi(0) = 0.3: B at angle 0.5 from ex gives sin(0.5 - 0.3) |B|.
  std::vector<double> q(s.coordinates().size());
  for (size_t c = 0; c < q.size(); ++c) q[c] = s.coordinates()[c].initial;
  q[s.FindCoordinate("B.x")] = 2.0 * std::cos(0.5);
  q[s.FindCoordinate("B.y")] = 2.0 * std::sin(0.5);
  EXPECT_NEAR(Evaluate(s.data(), "phi", q, 0.0), 2.0 * std::sin(0.2), 1e-14);
}

TEST(System, ErrorsNameTheLine) {
  {
    model::Model m = testing::SliderCrank();
    m.constraints[1].points[1] = "Z";
    EXPECT_EQ(ExpectModelErrorLine(m, "'Z'"), 21);
  }
  {
    model::Model m = testing::SliderCrank();
    m.groups[1].equations = {"rod"};  // 2 unknowns, 1 equation; slider in no group
    EXPECT_EQ(ExpectModelErrorLine(m, "slider"), 22);
  }
  {
    model::Model m = testing::SliderCrank();
    m.groups[1].equations = {"rod", "slider", "crank"};
    m.groups[0].equations = {"phi"};
    EXPECT_EQ(ExpectModelErrorLine(m, "equation per unknown"), 40);
  }
  {
    model::Model m = testing::SliderCrank();
    m.connections.clear();  // the rod uses B of the crank group
    EXPECT_EQ(ExpectModelErrorLine(m, "not a predecessor"), 21);
  }
  {
    model::Model m = testing::SliderCrank();
    m.connections.push_back({"rod", "crank", {}});
    EXPECT_EQ(ExpectModelErrorLine(m, "cycle"), 40);
  }
  {
    model::Model m = testing::SliderCrank();
    m.groups[1].unknowns = {"C", "B"};
    EXPECT_EQ(ExpectModelErrorLine(m, "unknown of groups"), 41);
  }
  {
    model::Model m = testing::SliderCrank();
    m.groups[1].unknowns = {"C", "A"};
    EXPECT_EQ(ExpectModelErrorLine(m, "fixed"), 41);
  }
  {
    model::Model m = testing::SliderCrank();
    m.points[1].at.pop_back();  // B with one coordinate in a planar model
    EXPECT_EQ(ExpectModelErrorLine(m, "coordinates"), 13);
  }
  {
    model::Model m = testing::SliderCrank();
    m.drivers[0].law = model::MotionLaw{};
    m.drivers[0].law.type = model::MotionLaw::Type::kTable;
    m.drivers[0].law.times = {0.0};
    m.drivers[0].law.values = {1.0};
    m.drivers[0].law.where.line = 31;
    EXPECT_EQ(ExpectModelErrorLine(m, "two knots"), 31);
  }
}

}  // namespace
}  // namespace gesim::kinematics

namespace gesim::kinematics {
namespace {

// An equation may use an ancestor that is not a direct predecessor (c uses Pa through b), and
// any number of times; a group that is not an ancestor is refused.
TEST(System, EquationsMayUseIndirectAncestors) {
  model::Model m;
  m.dimension = 2;
  for (const char* p : {"Pa", "Pb", "Pc"}) m.points.push_back(testing::MakePoint(p, {0, 0}, false));
  m.points[1].at = {1.0, 0.0};
  m.points[2].at = {2.0, 0.0};
  m.drivers.push_back(testing::CoordinateDriver("ax", "Pa", 0, testing::Linear(0.0, 0.0)));
  m.drivers.push_back(testing::CoordinateDriver("ay", "Pa", 1, testing::Linear(0.0, 0.0)));
  m.drivers.push_back(testing::CoordinateDriver("bx", "Pb", 0, testing::Linear(1.0, 0.0)));
  m.constraints.push_back(testing::Distance("ab", "Pa", "Pb", 1.0));
  m.drivers.push_back(testing::CoordinateDriver("cx", "Pc", 0, testing::Linear(2.0, 0.0)));
  m.constraints.push_back(testing::Distance("ac", "Pa", "Pc", 2.0));  // uses Pa.x and Pa.y
  m.groups.push_back(MakeGroup("a", {"Pa"}, {"ax", "ay"}));
  m.groups.push_back(MakeGroup("b", {"Pb"}, {"bx", "ab"}));
  m.groups.push_back(MakeGroup("c", {"Pc"}, {"cx", "ac"}));
  m.connections = {{"a", "b", {}}, {"b", "c", {}}};
  const System s = System::Compile(m);
  EXPECT_EQ(s.levels().size(), 3u);
  m.connections = {{"a", "b", {}}, {"c", "b", {}}};  // c before b: Pa is not c's ancestor
  EXPECT_THROW(System::Compile(m), ModelError);
}

}  // namespace
}  // namespace gesim::kinematics
