// The cost model of the autotuner: the time of one basic routine call as a function of the
// matrix size and sparsity, fitted to this machine's training samples, one curve family per
// (routine, backend, pattern, implicit threads I, concurrency c). c is how many copies of the
// routine ran at once (E explicit threads busy on one level), as in a run: memory bandwidth and
// caches are shared, so a call at c = 2 is slower than at c = 1.
//
// Between and beyond the trained points (docs/tuning.md, "The cost model"):
//  - size: piecewise linear in log(size) -> log(time) through the trained sizes of one
//    sparsity; beyond the first and last size the end segment's slope continues (a routine
//    trained at one size only gets the routine's nominal exponent: 3 for factorisation and
//    multiply, 2 for solve and add, 1 for assembly);
//  - sparsity: linear in time between the two trained sparsities around it; beyond them the
//    end pair's line continues, never below a tenth of the end value; one trained sparsity
//    is used for all;
//    multiply and add, and the factorisation and solve of dense-lapack, dense-blis and the GPU
//    backends, do not depend on the zeros: their samples of every sparsity make one curve
//    (median over the sparsities per size), so a disturbed sample is outvoted rather than
//    interpolated;
//  - concurrency: linear in log(time) between trained concurrencies, the nearest beyond them;
//  - pattern: the query's pattern when trained, else any trained pattern ("random" first).
// An exact power law a * n^p * (b - s) is therefore recovered exactly inside and outside the
// trained range. Nothing is extrapolated across backends or implicit thread counts: a
// configuration whose (routine, backend, I) was never trained has no prediction.
#ifndef GESIM_TUNING_COST_MODEL_H_
#define GESIM_TUNING_COST_MODEL_H_

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "gesim/store/database.h"

namespace gesim::tuning {

struct RoutineQuery {
  std::string routine;  // "factorisation", "solve", "multiply", "add", "assembly"
  std::string backend;
  std::string pattern = "random";
  int size = 0;
  int sparsity = 0;
  int implicit_threads = 1;
  int concurrent = 1;
};

class CostModel {
 public:
  CostModel() = default;
  // Samples with the same key and point (size, sparsity) are combined by their minimum (they
  // come from separate jobs: training passes, or scenarios with other routine mixes); samples
  // with a non-positive time or size are ignored.
  static CostModel Fit(const std::vector<store::TrainingSample>& samples);

  // Seconds per call, or nothing when (routine, backend, I) was never trained.
  std::optional<double> Predict(const RoutineQuery& query) const;
  // Why Predict gives nothing for `query` ("no training samples for factorisation on
  // sparse-klu with I=2; trained: ...").
  std::string Missing(const RoutineQuery& query) const;

  std::size_t curve_count() const { return curves_.size(); }
  std::size_t sample_count() const { return sample_count_; }

  // The nominal log-log exponent used for a routine trained at one size only.
  static double NominalExponent(const std::string& routine);

 private:
  // (routine, backend, pattern, I, c)
  using Key = std::tuple<std::string, std::string, std::string, int, int>;
  // sparsity -> (log size, log seconds), ascending in size
  using Curves = std::map<int, std::vector<std::pair<double, double>>>;

  double EvaluateSize(const std::string& routine, const std::vector<std::pair<double, double>>& c,
                      double log_size) const;
  double EvaluateCurves(const std::string& routine, const Curves& curves, int size,
                        int sparsity) const;

  std::map<Key, Curves> curves_;
  std::size_t sample_count_ = 0;
};

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_COST_MODEL_H_
