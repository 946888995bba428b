#include "gesim/run/run_memory.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv_writer.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::run {
namespace {

using tuning::FreshTestFolder;
using tuning::RunnableModel;
using tuning::TinyScenario;

exec::Configuration Threads(int e, int i) {
  exec::Configuration c;
  c.explicit_threads = e;
  c.implicit_threads = i;
  return c;
}

RunnableModel Scenario(int groups, int dim_t, int dim_sg, std::vector<std::string> routines,
                       int sparsity = 70) {
  model::Model m = TinyScenario(groups, dim_t, dim_sg, 4, sparsity);
  m.scenario->routines = std::move(routines);
  return RunnableModel::Compile(m, "scenario.yaml");
}

// Heap bytes in use (every arena, and the large blocks malloc maps on their own).
double HeapBytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks) + static_cast<double>(info.hblkhd);
}

// What preparing and initialising the workload really allocates (its matrices, the solvers'
// analyses and factorisations), measured, not computed.
double AllocatedByARun(const tuning::RunnableModel& model) {
  const double before = HeapBytes();
  const auto workload = model.MakeWorkload();
  workload->Prepare(std::vector<std::string>(model.groups().size(), "dense-small"), 1, {});
  EXPECT_TRUE(workload->Initialise());
  return HeapBytes() - before;
}

// Whether HeapBytes sees allocations: not under AddressSanitizer, whose allocator glibc's
// mallinfo2 does not know.
bool HeapIsMeasurable() {
  const double before = HeapBytes();
  std::vector<char> block(8 << 20, 1);
  const double during = HeapBytes();
  return block.back() == 1 && during - before >= (4 << 20);
}

TEST(RunMemory, TheEstimateOfASmallScenarioIsWithinAFactorOfTwoOfWhatItAllocates) {
  if (!HeapIsMeasurable()) {
    GTEST_SKIP() << "mallinfo2 does not see this build's allocator (AddressSanitizer): the heap "
                    "cannot be measured; the release build runs this test";
  }
  // The BLAS keeps its packing buffers for the process once a first multiply made them (the
  // per-thread part of the estimate): made here first, by a product large enough for BLIS's
  // packed path, so that the groups' own bytes are measured alike whichever test ran before.
  AllocatedByARun(Scenario(0, 400, 6, {"solve", "multiply", "add"}));
  for (const auto& routines :
       {std::vector<std::string>{"solve", "multiply", "add"}, std::vector<std::string>{"solve"}}) {
    const RunnableModel model = Scenario(4, 300, 200, routines);
    const MemoryEstimate e = EstimateMemory(model, Threads(1, 1));
    const double held = e.matrices + e.factorisations;
    const double real = AllocatedByARun(model);
    EXPECT_GT(real, held / 2) << routines.size() << " routines: estimate " << held;
    EXPECT_LT(real, held * 2) << routines.size() << " routines: estimate " << held;
    EXPECT_EQ(e.trajectory, 0.0);
  }
}

TEST(RunMemory, GrowsWithTheSquareOfTheDimensionsAndWithTheGroups) {
  const std::vector<std::string> all = {"solve", "multiply", "add"};
  const MemoryEstimate small = EstimateMemory(Scenario(4, 1000, 1000, all), Threads(1, 1));
  const MemoryEstimate twice = EstimateMemory(Scenario(4, 2000, 2000, all), Threads(1, 1));
  const MemoryEstimate wider = EstimateMemory(Scenario(9, 1000, 1000, all), Threads(1, 1));
  EXPECT_NEAR(twice.matrices / small.matrices, 4.0, 0.01);
  EXPECT_NEAR(twice.factorisations / small.factorisations, 4.0, 0.01);
  EXPECT_NEAR(wider.matrices / small.matrices, 2.0, 0.01);  // 10 groups against 5
  // Without multiply and add the three dense n x n buffers go, the factorisation stays.
  const MemoryEstimate solve = EstimateMemory(Scenario(4, 1000, 1000, {"solve"}), Threads(1, 1));
  EXPECT_LT(solve.matrices, small.matrices / 4);
  EXPECT_EQ(solve.factorisations, small.factorisations);
  // Five groups of 1000: 3 dense copies + the LU, 8 bytes each, 160 MB; the 300 000 entries of
  // each pattern and its values 42 MB; one thread 21 MB.
  EXPECT_GT(small.total(), 5 * 4 * 8e6 + 40e6);
  EXPECT_LT(small.total(), 5 * 4 * 8e6 + 70e6);
}

// The issue's scenario: dimT = dimSG = 20000, numSG = 50 passed `gesim check` and ran out of
// memory after 9.5 GB.
TEST(RunMemory, TheIssuesScenarioIsRefusedBeforeAnythingIsAllocated) {
  const RunnableModel model = Scenario(50, 20000, 20000, {"solve", "multiply", "add"});
  const double before = HeapBytes();
  const MemoryEstimate e = EstimateMemory(model, Threads(1, 1));
  EXPECT_LT(HeapBytes() - before, 1e6);
  EXPECT_GT(e.total(), 51 * 4 * 8.0 * 20000 * 20000);
  const std::string why = MemoryRefusal(model, e, 16e9);
  EXPECT_NE(why.find("more than the 16 GB this machine has"), std::string::npos) << why;
  EXPECT_NE(why.find("lower dimT, dimSG or numSG"), std::string::npos) << why;
  EXPECT_THROW(CheckMemoryFits(model, e, /*allow_large=*/false), Error);
  EXPECT_NO_THROW(CheckMemoryFits(model, e, /*allow_large=*/true));
  // What fits is not refused, nor anything when the machine's memory is unknown.
  EXPECT_EQ(MemoryRefusal(model, e, 2 * e.total()), "");
  EXPECT_EQ(MemoryRefusal(model, e, 0.0), "");
}

TEST(RunMemory, AMechanismsTrajectoryIsItsRecordersSize) {
  model::Model m = mechanisms::MakeMechanism("slider-crank");
  m.settings.t_incr = 0.001;
  m.settings.t_end = 2.0;
  const RunnableModel model = RunnableModel::Compile(m, "crank.yaml");
  const MemoryEstimate e = EstimateMemory(model, Threads(1, 1));
  EXPECT_EQ(e.steps, 2000);
  const output::TrajectoryRecorder recorder(*model.system(), 0);
  EXPECT_EQ(e.trajectory, 8.0 * 2001 * recorder.columns());
  // Streamed to its file (gesim run), the trajectory is a row and the writer's buffer, whatever
  // the number of steps.
  const MemoryEstimate streamed = EstimateMemory(model, Threads(1, 1), false);
  EXPECT_EQ(streamed.trajectory,
            8.0 * recorder.columns() + static_cast<double>(output::kCsvWriterBufferBytes));
  // trajectoryEvery keeps fewer rows in memory: steps 0, 7, ..., 1995 and 2000.
  m.settings.trajectory_every = 7;
  const RunnableModel sparse = RunnableModel::Compile(m, "crank.yaml");
  EXPECT_EQ(EstimateMemory(sparse, Threads(1, 1)).trajectory,
            8.0 * (1 + 285 + 1) * recorder.columns());
  m.settings.trajectory_every = 1;
  EXPECT_GT(e.matrices, 0.0);
  EXPECT_GT(e.factorisations, 0.0);
  // A trajectory too long for the machine says to record fewer steps.
  m.settings.t_incr = 1e-7;
  m.settings.t_end = 100.0;
  const RunnableModel longer = RunnableModel::Compile(m, "crank.yaml");
  const std::string why = MemoryRefusal(longer, EstimateMemory(longer, Threads(1, 1)), 8e9);
  EXPECT_NE(why.find("record fewer steps"), std::string::npos) << why;
  EXPECT_EQ(MemoryRefusal(longer, EstimateMemory(longer, Threads(1, 1), false), 8e9), "");
}

TEST(RunMemory, ThreadsAddTheirStacks) {
  const RunnableModel model = Scenario(2, 8, 6, {"solve"});
  const MemoryEstimate one = EstimateMemory(model, Threads(1, 1));
  const MemoryEstimate many = EstimateMemory(model, Threads(4, 8));
  EXPECT_EQ(many.threads, 32);
  EXPECT_EQ(many.thread_stacks, 32 * kBytesPerThread);  // solve only: no packing buffers
  EXPECT_EQ(many.total() - one.total(), 31 * kBytesPerThread);
  const std::string why = MemoryRefusal(model, EstimateMemory(model, Threads(1024, 1)), 1e9);
  EXPECT_NE(why.find("use fewer threads"), std::string::npos) << why;
  const RunnableModel dense = Scenario(2, 8, 6, {"solve", "multiply"});
  EXPECT_EQ(EstimateMemory(dense, Threads(4, 8)).thread_stacks,
            32 * (kBytesPerThread + kPackingBytesPerThread));
}

TEST(RunMemory, TheMachinesMemoryIsKnownAndPlausible) {
  const double bytes = MachineMemoryBytes();
  EXPECT_GT(bytes, 256e6);
  EXPECT_LT(bytes, 1e15);
}

TEST(RunMemory, BytesAreWrittenForPeople) {
  EXPECT_EQ(FormatBytes(0), "0 B");
  EXPECT_EQ(FormatBytes(999), "999 B");
  EXPECT_EQ(FormatBytes(1000), "1 kB");
  EXPECT_EQ(FormatBytes(9.61e9), "9.61 GB");
  EXPECT_EQ(FormatBytes(320e6), "320 MB");
  MemoryEstimate e;
  e.steps = 100;
  e.matrices = 3.2e9;
  e.factorisations = 1.6e9;
  e.thread_stacks = 4e6;
  EXPECT_EQ(Describe(e),
            "about 4.8 GB (matrices 3.2 GB, factorisations 1.6 GB, trajectory 0 B, 1 thread "
            "4 MB)");
}

}  // namespace
}  // namespace gesim::run
