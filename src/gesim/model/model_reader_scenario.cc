// A synthetic model's scenario section: the workload of generated matrices (numSG, dimT, dimSG,
// sparsity, pattern, routines, seed). Its groups are read with the mechanism's
// (model_reader_shared.cc).
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gesim/model/model_reader_internal.h"

namespace gesim::model::internal {

void Reader::ReadScenario(const YAML::Node& n) {
  Scenario& sc = model_.scenario.emplace();
  sc.where = Where(n);
  const std::string example = "{numSG: 6, dimT: 12, dimSG: 15, sparsity: 70, nIntIter: 1}";
  std::optional<Entries> e = SectionMap(
      n, "scenario",
      {"numSG", "dimT", "dimSG", "sparsity", "nIntIter", "pattern", "routines", "seed"}, example);
  if (!e) return;
  KeyLocations& at = sc.key_where;
  IntegerKey(*e, "scenario", "numSG", "6", at, sc.num_sg);
  IntegerKey(*e, "scenario", "dimT", "12", at, sc.dim_t);
  IntegerKey(*e, "scenario", "dimSG", "15", at, sc.dim_sg);
  IntegerKey(*e, "scenario", "sparsity", "70", at, sc.sparsity);
  IntegerKey(*e, "scenario", "nIntIter", "1", at, sc.n_int_iter);
  if (const YAML::Node* v = Key(*e, "pattern", at)) {
    using P = Scenario::Pattern;
    static const std::vector<std::pair<std::string, P>> patterns = {
        {"random", P::kRandom}, {"banded", P::kBanded}, {"block", P::kBlock}};
    bool found = false;
    for (const auto& [name, pattern] : patterns) {
      if (v->IsScalar() && v->Scalar() == name) {
        sc.pattern = pattern;
        found = true;
      }
    }
    if (!found) {
      Error(*v, "scenario", "'pattern' must be random, banded or block, not " + Describe(*v),
            "write pattern: random (zeros anywhere, as the paper), banded (the nearest "
            "diagonals) or block (diagonal blocks, as a multibody Jacobian)");
    }
  }
  if (auto r =
          TextList(*e, "scenario", "routines", "a routine name", "[solve, multiply, add]", at)) {
    sc.routines = *r;
  }
  if (const YAML::Node* v = Key(*e, "seed", at)) {
    if (std::optional<unsigned> seed = WholeNumber<unsigned>(*v)) {
      sc.seed = *seed;
    } else {
      Error(*v, "scenario",
            "'seed' must be a whole number from 0 to " +
                std::to_string(std::numeric_limits<unsigned>::max()) + ", not " + Describe(*v),
            "write seed: 1 (the same seed gives the same matrices)");
    }
  }
}

}  // namespace gesim::model::internal
