#include "gesim/tuning/routine_training.h"

#include <gtest/gtest.h>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/model/model.h"

namespace gesim::tuning {
namespace {

TEST(RoutineTraining, OneSamplePerRoutineFromEveryCopyAndRepetition) {
  KernelTiming timing;
  timing.size = 12;
  timing.sparsity = 50;
  timing.routines = {Routine::kFactorisation, Routine::kSolve, Routine::kMultiply};
  timing.backend = "sparse-klu";
  timing.concurrent = 2;
  timing.repetitions = 3;
  timing.min_seconds = 0.0;
  const auto samples = TimeKernel(timing);
  ASSERT_EQ(samples.size(), 4u);  // assembly first, then the routines
  EXPECT_EQ(samples[0].routine, "assembly");
  EXPECT_EQ(samples[1].routine, "factorisation");
  EXPECT_EQ(samples[2].routine, "solve");
  EXPECT_EQ(samples[3].routine, "multiply");
  for (const auto& s : samples) {
    EXPECT_EQ(s.size, 12);
    EXPECT_EQ(s.sparsity, 50);
    EXPECT_EQ(s.pattern, "random");
    EXPECT_EQ(s.backend, "sparse-klu");
    EXPECT_GE(s.concurrent, 1);  // what OpenMP gave (2 unless the machine limits threads)
    EXPECT_LE(s.concurrent, 2);
    EXPECT_EQ(s.calls, 3 * s.concurrent);
    EXPECT_GT(s.seconds, 0.0);
  }
}

TEST(RoutineTraining, MinimumTimeAddsRepetitions) {
  KernelTiming timing;
  timing.size = 4;
  timing.routines = {Routine::kFactorisation, Routine::kSolve};  // a scenario's "solve"
  timing.repetitions = 1;
  timing.min_seconds = 0.005;  // calls of microseconds: many more than one repetition
  const auto samples = TimeKernel(timing);
  ASSERT_EQ(samples.size(), 3u);  // assembly, factorisation, solve
  EXPECT_GT(samples[1].calls, 1);
  EXPECT_LE(samples[1].calls, 1000);
}

TEST(RoutineTraining, UnknownBackendFailsBeforeTiming) {
  KernelTiming timing;
  timing.size = 4;
  timing.routines = {Routine::kSolve};
  timing.backend = "no-such-backend";
  EXPECT_THROW(TimeKernel(timing), linalg::UnknownBackendError);
}

// A team of 65536 copies would crash inside the OpenMP runtime: refused before it opens.
TEST(RoutineTraining, MoreCopiesThanTheThreadLimitAreRefused) {
  KernelTiming timing;
  timing.size = 4;
  timing.routines = {Routine::kSolve};
  timing.concurrent = 65536;
  EXPECT_THROW(TimeKernel(timing), ArgumentError);
  timing.concurrent = 2;
  timing.implicit_threads = model::kMaxThreads;
  EXPECT_THROW(TimeKernel(timing), ArgumentError);
}

}  // namespace
}  // namespace gesim::tuning
