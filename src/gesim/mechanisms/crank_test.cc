#include "gesim/mechanisms/crank.h"

#include <gtest/gtest.h>

#include <numbers>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/mechanisms/builder.h"

namespace gesim::mechanisms {
namespace {

constexpr double kPi = std::numbers::pi;

MechanismInfo Info() {
  MechanismInfo info;
  info.name = "crank-only";
  info.parameters = CrankParameterSpecs();
  return info;
}

TEST(Crank, LinearLawTurnsAtTheGivenRevolutionsPerSecond) {
  const model::MotionLaw law =
      CrankLaw(Parameters(Info(), {{"crank-angle", "30"}, {"crank-speed", "2"}}));
  ASSERT_EQ(law.type, model::MotionLaw::Type::kLinear);
  const LawValue v = EvaluateLaw(law, 0.25);
  EXPECT_DOUBLE_EQ(v.value, kPi / 6.0 + 4.0 * kPi * 0.25);
  EXPECT_DOUBLE_EQ(v.rate, 4.0 * kPi);
}

TEST(Crank, HarmonicLawOscillatesAboutTheAngle) {
  const model::MotionLaw law = CrankLaw(Parameters(Info(), {{"crank-law", "harmonic"},
                                                            {"crank-angle", "90"},
                                                            {"crank-amplitude", "45"},
                                                            {"crank-frequency", "0.5"}}));
  ASSERT_EQ(law.type, model::MotionLaw::Type::kHarmonic);
  EXPECT_DOUBLE_EQ(EvaluateLaw(law, 0.5).value, kPi / 2.0 + kPi / 4.0);  // sin(pi/2) = 1
  EXPECT_DOUBLE_EQ(EvaluateLaw(law, 0.0).rate, kPi / 4.0 * kPi);         // amplitude * 2 pi f
}

TEST(Crank, EveryParameterIsCheckedEvenWhenUnused) {
  EXPECT_THROW(CrankLaw(Parameters(Info(), {{"crank-amplitude", "lots"}})), ArgumentError);
  EXPECT_THROW(CrankLaw(Parameters(Info(), {{"crank-frequency", "0"}})), ArgumentError);
  EXPECT_THROW(CrankLaw(Parameters(Info(), {{"crank-law", "random"}})), ArgumentError);
}

}  // namespace
}  // namespace gesim::mechanisms
