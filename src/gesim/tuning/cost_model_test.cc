#include "gesim/tuning/cost_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

namespace gesim::tuning {
namespace {

// A closed-form machine: t = a * n^p * (b - s / 100) for the factorisation on "sparse-klu".
double Law(int n, int s, double a = 2e-10, double p = 2.7, double b = 1.3) {
  return a * std::pow(n, p) * (b - s / 100.0);
}

std::vector<store::TrainingSample> Samples(int concurrent = 1, double a = 2e-10) {
  std::vector<store::TrainingSample> samples;
  for (int n : {50, 100, 200, 400}) {
    for (int s : {20, 50, 80}) {
      store::TrainingSample t;
      t.routine = "factorisation";
      t.backend = "sparse-klu";
      t.pattern = "random";
      t.size = n;
      t.sparsity = s;
      t.concurrent = concurrent;
      t.seconds = Law(n, s, a);
      samples.push_back(t);
    }
  }
  return samples;
}

RoutineQuery Query(int n, int s, int c = 1) {
  RoutineQuery q;
  q.routine = "factorisation";
  q.backend = "sparse-klu";
  q.size = n;
  q.sparsity = s;
  q.concurrent = c;
  return q;
}

TEST(CostModel, DenseWorkIsOneCurveOverEverySparsity) {
  // multiply is dense whatever the zeros, as a dense backend's factorisation is: the samples of
  // every sparsity make one curve, so one bad point (n = 200 at 50 %) is outvoted at its size.
  std::vector<store::TrainingSample> samples;
  for (const char* routine : {"multiply", "factorisation"}) {
    for (int n : {100, 200, 400}) {
      for (int s : {20, 50, 80}) {
        store::TrainingSample t;
        t.routine = routine;
        t.backend = "dense-blis";
        t.size = n;
        t.sparsity = s;
        t.seconds = 1e-9 * n * n * n * (n == 200 && s == 50 ? 4.0 : 1.0);
        samples.push_back(t);
      }
    }
  }
  const CostModel model = CostModel::Fit(samples);
  for (const char* routine : {"multiply", "factorisation"}) {
    for (int s : {35, 50, 65, 95}) {
      RoutineQuery q;
      q.routine = routine;
      q.backend = "dense-blis";
      q.size = 200;
      q.sparsity = s;
      const auto t = model.Predict(q);
      ASSERT_TRUE(t.has_value());
      EXPECT_NEAR(*t, 1e-9 * 200 * 200 * 200, 1e-12) << routine << " s=" << s;
    }
  }
}

TEST(CostModel, RecoversAPowerLawInsideAndOutsideTheTrainedRange) {
  const CostModel model = CostModel::Fit(Samples());
  EXPECT_EQ(model.sample_count(), 12u);
  EXPECT_EQ(model.curve_count(), 1u);
  // Trained points, sizes between them, sizes beyond both ends (end-slope extrapolation),
  // sparsities between and beyond the trained ones (linear in sparsity).
  for (int n : {50, 75, 100, 150, 300, 400, 600, 1600, 20, 12}) {
    for (int s : {20, 35, 50, 65, 80, 90, 0}) {
      const auto t = model.Predict(Query(n, s));
      ASSERT_TRUE(t.has_value());
      EXPECT_NEAR(*t / Law(n, s), 1.0, 1e-9) << "n=" << n << " s=" << s;
    }
  }
}

TEST(CostModel, TheLeastDisturbedSampleOfAPointCounts) {
  std::vector<store::TrainingSample> samples = Samples();
  // The same point timed again by other jobs, each disturbed (slower): the fastest counts.
  for (double factor : {10.0, 1.5, 3.0}) {
    store::TrainingSample t = samples[3];
    ASSERT_EQ(t.size, 100);
    ASSERT_EQ(t.sparsity, 20);
    t.seconds = Law(100, 20) * factor;
    samples.push_back(t);
  }
  samples[3].seconds *= 1.2;  // the first job disturbed too, least of all but one
  const CostModel model = CostModel::Fit(samples);
  EXPECT_NEAR(*model.Predict(Query(100, 20)) / Law(100, 20), 1.2, 1e-12);
}

TEST(CostModel, APooledCurveTakesTheMedianOverSparsitiesOfEachPointsLeast) {
  // Multiply does not depend on the zeros: three sparsities at one size, two jobs each.
  std::vector<store::TrainingSample> samples;
  for (const auto& [sparsity, first, second] : std::vector<std::tuple<int, double, double>>{
           {50, 1.0, 4.0}, {70, 5.0, 2.0}, {85, 9.0, 8.0}}) {
    for (double seconds : {first, second}) {
      store::TrainingSample t;
      t.routine = "multiply";
      t.backend = "dense-blis";
      t.pattern = "random";
      t.size = 100;
      t.sparsity = sparsity;
      t.seconds = seconds;
      t.calls = 1;
      samples.push_back(t);
    }
  }
  RoutineQuery q;
  q.routine = "multiply";
  q.backend = "dense-blis";
  q.size = 100;
  q.sparsity = 60;
  // Least per sparsity: 1, 2, 8; their median: 2 (the plain median of all six would be 4.5).
  EXPECT_NEAR(*CostModel::Fit(samples).Predict(q), 2.0, 1e-12);
}

TEST(CostModel, InterpolatesConcurrencyInLogTimeAndClampsBeyond) {
  std::vector<store::TrainingSample> samples = Samples(1, 2e-10);
  for (const auto& s : Samples(4, 8e-10)) samples.push_back(s);  // four copies: 4x slower
  const CostModel model = CostModel::Fit(samples);
  EXPECT_NEAR(*model.Predict(Query(300, 50, 1)) / Law(300, 50, 2e-10), 1.0, 1e-9);
  EXPECT_NEAR(*model.Predict(Query(300, 50, 4)) / Law(300, 50, 8e-10), 1.0, 1e-9);
  // c = 2 lies 1/3 of the way from 1 to 4: 4^(1/3) times slower than c = 1.
  EXPECT_NEAR(*model.Predict(Query(300, 50, 2)) / Law(300, 50, 2e-10), std::cbrt(4.0), 1e-9);
  EXPECT_NEAR(*model.Predict(Query(300, 50, 8)) / Law(300, 50, 8e-10), 1.0, 1e-9);
}

TEST(CostModel, OneTrainedSizeUsesTheNominalExponent) {
  store::TrainingSample t;
  t.routine = "solve";
  t.backend = "sparse-klu";
  t.size = 100;
  t.sparsity = 70;
  t.seconds = 1e-5;
  const CostModel model = CostModel::Fit({t});
  RoutineQuery q;
  q.routine = "solve";
  q.backend = "sparse-klu";
  q.size = 200;
  q.sparsity = 10;                              // one sparsity trained: used for all
  EXPECT_NEAR(*model.Predict(q), 4e-5, 1e-15);  // exponent 2 for a solve
}

TEST(CostModel, FallsBackToAnotherPatternButNeverAnotherBackendOrThreadCount) {
  const CostModel model = CostModel::Fit(Samples());
  RoutineQuery q = Query(100, 50);
  q.pattern = "banded";
  ASSERT_TRUE(model.Predict(q).has_value());
  EXPECT_NEAR(*model.Predict(q) / Law(100, 50), 1.0, 1e-9);
  q.implicit_threads = 2;
  EXPECT_FALSE(model.Predict(q).has_value());
  EXPECT_NE(model.Missing(q).find("no training samples for factorisation on sparse-klu with "
                                  "I=2; trained: sparse-klu I=1"),
            std::string::npos)
      << model.Missing(q);
  q = Query(100, 50);
  q.backend = "sparse-umfpack";
  EXPECT_FALSE(model.Predict(q).has_value());
  q = Query(100, 50);
  q.routine = "multiply";
  EXPECT_FALSE(model.Predict(q).has_value());
  EXPECT_NE(model.Missing(q).find("no multiply samples at all"), std::string::npos);
}

TEST(CostModel, IgnoresSamplesWithoutATime) {
  auto samples = Samples();
  samples[0].seconds = 0.0;
  samples[1].seconds = std::nan("");
  samples[2].size = 0;
  EXPECT_EQ(CostModel::Fit(samples).sample_count(), 9u);
  EXPECT_FALSE(CostModel::Fit({}).Predict(Query(10, 10)).has_value());
}

}  // namespace
}  // namespace gesim::tuning
