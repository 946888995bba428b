#include "gesim/run/mode.h"

#include <gtest/gtest.h>

#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::run {
namespace {

TEST(ModeTest, EveryNameParsesBackToItsMode) {
  for (Mode m : AllModes()) {
    ASSERT_TRUE(FindMode(ModeName(m)).has_value()) << ModeName(m);
    EXPECT_EQ(*FindMode(ModeName(m)), m);
    EXPECT_EQ(ParseMode(ModeName(m)), m);
  }
  EXPECT_EQ(ModeList(), "simple, normal, training, autotuning");
}

TEST(ModeTest, UnknownNamesAreRefusedNamingTheChoices) {
  EXPECT_FALSE(FindMode("Simple").has_value());
  EXPECT_FALSE(FindMode("").has_value());
  try {
    ParseMode("fast", " in the config section of m.yaml");
    FAIL() << "no error";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown mode 'fast' in the config section of m.yaml; modes: simple, normal, "
              "training, autotuning");
    EXPECT_EQ(e.reason(), "unknown-mode");
  }
}

}  // namespace
}  // namespace gesim::run
