#include "gesim/core/machine.h"

#include <gtest/gtest.h>

#include <fstream>

namespace gesim {
namespace {

TEST(MachineTest, ReportsCoresAndCpu) {
  const MachineInfo& m = ThisMachine();
  EXPECT_GE(m.logical_cores, 1);
  EXPECT_FALSE(m.cpu_model.empty());
  EXPECT_FALSE(m.os.empty());
  EXPECT_EQ(&m, &ThisMachine());  // probed once
}

}  // namespace
}  // namespace gesim
