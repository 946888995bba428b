#include "gesim/exec/devices.h"

#include <gtest/gtest.h>

#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/model/model.h"
#ifdef GESIM_HAVE_CUDA
#include "gesim/linalg/cuda_device.h"
#endif

namespace gesim::exec {
namespace {

Configuration Threads(int e, int i, int gpus = 0) {
  Configuration c;
  c.explicit_threads = e;
  c.implicit_threads = i;
  c.gpus = gpus;
  return c;
}

std::string Refusal(const Configuration& c, int cores, int gpus, bool allow = false) {
  try {
    CheckMachineFits(c, cores, gpus, allow);
  } catch (const ArgumentError& e) {
    return e.what();
  }
  return "";
}

TEST(Devices, ThreadsUpToTheCoresFit) {
  EXPECT_EQ(Refusal(Threads(1, 1), 1, 0), "");
  EXPECT_EQ(Refusal(Threads(2, 4), 8, 0), "");
  EXPECT_EQ(Refusal(Threads(8, 1), 8, 0), "");
}

TEST(Devices, ExplicitTimesImplicitAboveTheCoresIsRefusedUnlessAllowed) {
  const std::string why = Refusal(Threads(2, 2), 2, 0);
  EXPECT_NE(why.find("E x I = 4"), std::string::npos) << why;
  EXPECT_NE(why.find("2 logical cores"), std::string::npos) << why;
  EXPECT_NE(why.find("oversubscription"), std::string::npos) << why;
  EXPECT_EQ(Refusal(Threads(2, 2), 2, 0, /*allow=*/true), "");
  EXPECT_NE(Refusal(Threads(3, 1), 2, 0), "");
  EXPECT_NE(Refusal(Threads(1, 3), 2, 0), "");
}

TEST(Devices, ThreadCountsBelowOneAreRefusedEvenWhenOversubscribing) {
  EXPECT_NE(Refusal(Threads(0, 1), 8, 0, true), "");
  EXPECT_NE(Refusal(Threads(1, 0), 8, 0, true), "");
}

// 65536 x 1 with oversubscription crashed inside libgomp, 40000 aborted it without a word.
TEST(Devices, MoreThanTheThreadLimitIsRefusedEvenWhenOversubscribing) {
  EXPECT_EQ(Refusal(Threads(model::kMaxThreads, 1), 8, 0, /*allow=*/true), "");
  EXPECT_EQ(Refusal(Threads(32, 32), 8, 0, /*allow=*/true), "");
  const std::string why = Refusal(Threads(65536, 1), 8, 0, /*allow=*/true);
  EXPECT_NE(why.find("E x I = 65536"), std::string::npos) << why;
  EXPECT_NE(why.find(std::to_string(model::kMaxThreads)), std::string::npos) << why;
  EXPECT_NE(Refusal(Threads(40000, 1), 8, 0, true), "");
  EXPECT_NE(Refusal(Threads(1, model::kMaxThreads + 1), 8, 0, true), "");
  EXPECT_NE(Refusal(Threads(33, 32), 8, 0, true), "");
  // The product is taken without overflow: 65536 x 65536 is not 0.
  EXPECT_NE(Refusal(Threads(65536, 65536), 8, 0, true), "");
  // A machine with more cores than the limit does not lift it.
  EXPECT_NE(Refusal(Threads(2048, 1), 4096, 0), "");
}

TEST(Devices, MoreGpusThanTheMachineHasAreRefusedNamingBothCounts) {
  const std::string none = Refusal(Threads(2, 1, 1), 8, 0);
  EXPECT_NE(none.find("1 GPU asked for"), std::string::npos) << none;
  EXPECT_NE(none.find("none"), std::string::npos) << none;
  const std::string two = Refusal(Threads(4, 1, 3), 8, 2);
  EXPECT_NE(two.find("3 GPUs asked for"), std::string::npos) << two;
  EXPECT_NE(two.find("has 2"), std::string::npos) << two;
  // The library names the count; the CLI adds where its devices are listed (by the reason).
  EXPECT_EQ(two.find("gesim "), std::string::npos) << two;
  try {
    CheckMachineFits(Threads(4, 1, 3), 8, 2, false);
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.reason(), "too-many-gpus");
  }
  EXPECT_EQ(Refusal(Threads(4, 1, 2), 8, 2), "");
  EXPECT_NE(Refusal(Threads(4, 1, -1), 8, 2), "");
}

TEST(Devices, EachGpuNeedsAnExplicitThread) {
  const std::string why = Refusal(Threads(1, 1, 2), 8, 4);
  EXPECT_NE(why.find("E >= 2"), std::string::npos) << why;
  EXPECT_EQ(Refusal(Threads(2, 1, 2), 8, 4), "");
}

// The count the refusals use is the one the gpu backends see: the runtime's device list, and no
// device exactly when the runtime gives a reason.
TEST(Devices, GpuCountIsTheCudaRuntimesDeviceList) {
#ifdef GESIM_HAVE_CUDA
  EXPECT_EQ(static_cast<std::size_t>(GpuCount()), linalg::cuda::Devices().size());
  EXPECT_EQ(GpuCount() == 0, !linalg::cuda::NoDeviceReason().empty());
#else
  EXPECT_EQ(GpuCount(), 0);
#endif
}

}  // namespace
}  // namespace gesim::exec
