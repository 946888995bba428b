#include "gesim/kinematics/model_check_numeric.h"

#include <gtest/gtest.h>

#include <string>

#include "gesim/kinematics/test_models.h"

namespace gesim::kinematics {
namespace {

using testing::SliderCrank;

std::string All(const Diagnostics& d) {  // for failure messages
  std::string s;
  for (const auto& x : d) s += x.Format("m.yaml") + "\n";
  return s;
}

TEST(CheckNumerics, AGoodModelHasNoFindings) {
  EXPECT_TRUE(CheckNumerics(SliderCrank()).empty()) << All(CheckNumerics(SliderCrank()));
  EXPECT_TRUE(CheckNumerics(testing::SpatialBody()).empty())
      << All(CheckNumerics(testing::SpatialBody()));
  testing::SliderCrankParameters p;
  p.grouped = false;
  EXPECT_TRUE(CheckNumerics(SliderCrank(p)).empty()) << All(CheckNumerics(SliderCrank(p)));
}

TEST(CheckNumerics, TooManyDrivers) {
  model::Model m = SliderCrank();
  m.drivers.push_back(testing::CoordinateDriver("piston", "C", 0, testing::Linear(2.0, 0.0), 31));
  m.groups[1].equations.push_back("piston");
  const Diagnostics d = CheckNumerics(m);
  ASSERT_EQ(d.size(), 1u) << All(d);
  EXPECT_EQ(d[0].line, 31);
  EXPECT_EQ(d[0].element, "piston");
  EXPECT_NE(d[0].message.find("2 driver equations"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].message.find("mobility is 1"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].hint.find("remove 1 driver equation (piston, line 31)"), std::string::npos)
      << d[0].hint;
}

TEST(CheckNumerics, TooFewDrivers) {
  model::Model m = SliderCrank();
  m.drivers.clear();
  m.groups[0].equations = {"crank"};
  const Diagnostics d = CheckNumerics(m);
  ASSERT_EQ(d.size(), 1u) << All(d);
  EXPECT_EQ(d[0].line, 22);  // the last constraint: where drivers would follow
  EXPECT_NE(d[0].message.find("0 driver equations"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].message.find("mobility is 1"), std::string::npos) << d[0].message;
  EXPECT_EQ(d[0].element, "slider");
  EXPECT_NE(d[0].hint.find("add 1 driver equation (one"), std::string::npos) << d[0].hint;
}

TEST(CheckNumerics, ARedundantConstraintIsBlamedBeforeTheDrivers) {
  // The rod replaced by the slider condition written again: 4 unknowns, 3 constraints of rank
  // 2, so the mobility is 2 and the one driver looks one short; the fault is the redundancy.
  testing::SliderCrankParameters p;
  p.grouped = false;
  model::Model m = SliderCrank(p);
  m.constraints[1] = testing::Dot("slider2", testing::Diff("A", "C"), testing::Vec("n"), 0.3, 21);
  // One explicit group: without groups, the automatic decomposition would refuse the structure
  // first (C.x in no equation), before this rank analysis.
  m = testing::OneGroup(m);
  const Diagnostics d = CheckNumerics(m);
  ASSERT_EQ(d.size(), 2u) << All(d);
  EXPECT_EQ(d[0].line, 22);  // the later of the two equal rows
  EXPECT_EQ(d[0].element, "slider");
  EXPECT_NE(d[0].message.find("redundant"), std::string::npos) << d[0].message;
  EXPECT_EQ(d[1].line, 22);
  EXPECT_EQ(d[1].element, "slider");
  EXPECT_NE(d[1].message.find("1 driver equation but its mobility is 2"), std::string::npos)
      << d[1].message;
  EXPECT_NE(d[1].hint.find("replace the redundant constraint first (slider, line 22)"),
            std::string::npos)
      << d[1].hint;
  EXPECT_EQ(d[1].hint.find("add 1"), std::string::npos) << d[1].hint;
}

TEST(CheckNumerics, ARedundantConstraintIsNamed) {
  // The slider condition written twice: 4 constraints of rank 3 on 4 unknowns.
  model::Model m = SliderCrank();
  m.constraints.push_back(
      testing::Dot("slider_again", testing::Diff("A", "C"), testing::Vec("n"), 0.3, 23));
  const Diagnostics d = CheckNumerics(m);
  ASSERT_GE(d.size(), 1u);
  EXPECT_EQ(d[0].line, 23) << All(d);
  EXPECT_EQ(d[0].element, "slider_again");
  EXPECT_NE(d[0].message.find("redundant"), std::string::npos) << d[0].message;
  // With the redundancy the mobility is 4 - 3 = 1: the one driver is right, no other finding.
  EXPECT_EQ(d.size(), 1u) << All(d);
}

TEST(CheckNumerics, AModelThatDoesNotAssembleAtTimeZero) {
  // Slider on y = 3: at t = 0 (phi = 0.3) the rod (l = 2.5) cannot reach it from B, since
  // |r sin(phi) - e| = 2.7 > l.
  model::Model m = SliderCrank();
  m.constraints[2].value = 3.0;
  const Diagnostics d = CheckNumerics(m);
  ASSERT_EQ(d.size(), 1u) << All(d);
  EXPECT_EQ(d[0].line, 41);  // the group 'rod'
  EXPECT_EQ(d[0].element, "rod");
  EXPECT_NE(d[0].message.find("does not assemble"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].message.find("residual"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].hint.find("move the initial guesses (at:)"), std::string::npos) << d[0].hint;
  EXPECT_NE(d[0].hint.find("check the lengths"), std::string::npos) << d[0].hint;
  EXPECT_NE(d[0].hint.find("the loop may not close at t = 0"), std::string::npos) << d[0].hint;
}

TEST(CheckNumerics, ASingularGroupAtTheAssembledConfiguration) {
  // C = (1, 0) with C.x = 1 on the unit circle: assembled, but the Jacobian is singular.
  const model::Model m = testing::CircleDriven(testing::Linear(1.0, 0.0), {1.0, 0.0}, 1.0, 0.1);
  const Diagnostics d = CheckNumerics(m);
  ASSERT_EQ(d.size(), 1u) << All(d);
  EXPECT_EQ(d[0].line, 8);
  EXPECT_EQ(d[0].element, "circle");
  EXPECT_NE(d[0].message.find("singular"), std::string::npos) << d[0].message;
}

TEST(CheckNumerics, ACompileFailureBecomesADiagnosticWithItsLine) {
  model::Model m = SliderCrank();
  m.constraints[0].points = {"A", "nowhere"};
  const Diagnostics d = CheckNumerics(m);
  ASSERT_EQ(d.size(), 1u) << All(d);
  EXPECT_EQ(d[0].line, 20);
  EXPECT_NE(d[0].message.find("nowhere"), std::string::npos) << d[0].message;
}

}  // namespace
}  // namespace gesim::kinematics
