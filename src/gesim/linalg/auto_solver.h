// auto: the backend chosen per group. A group of n <= kSmallSize unknowns goes straight to
// dense-small (its fixed costs are what count there, and dense-small has the least); a larger
// group analyses every candidate backend once, then on its first Factorise (the Jacobian at the
// start of the initial assembly) times a few factorise + solve repetitions of each on those
// values, within kBudgetSeconds in all, and keeps the fastest. The others are freed then; every
// later call goes to the chosen backend alone, so the time-step loop pays nothing for the choice.
// What was chosen and why is decision() (summary.json, `gesim bench model`).
#ifndef GESIM_LINALG_AUTO_SOLVER_H_
#define GESIM_LINALG_AUTO_SOLVER_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

inline constexpr const char* kAutoBackend = "auto";

// A candidate backend: its registry name and a factory.
struct AutoCandidate {
  std::string name;
  std::function<std::unique_ptr<LinearSolver>()> factory;
};

// One candidate's calibration: the fastest factorise + solve it took on the group's Jacobian;
// `failed` when its analysis or factorisation threw (then it is not chosen).
struct CandidateTime {
  std::string backend;
  double solve_seconds = 0.0;
  int repetitions = 0;
  bool failed = false;
};

struct BackendDecision {
  std::string backend;  // the backend chosen ("" before the first Factorise of a large group)
  // "small": n <= kSmallSize, no calibration; "calibrated": the fastest of `candidates`;
  // "fallback": every candidate failed on the first Jacobian (singular to working precision), so
  // dense-small stays (that Factorise throws its error) and nothing calibrates again, not even a
  // later step's Factorise (no calibration, and no allocation, inside the time-step loop).
  std::string reason;
  std::vector<CandidateTime> candidates;
  double calibration_seconds = 0.0;  // analyses and calibration together
};

class AutoSolver final : public LinearSolver {
 public:
  // At or below this size dense-small won every case of `gesim bench solvers --sizes
  // 4,...,48 --sparsity 50,75,90` by 1.7x or more (docs/executor.md, "The auto backend").
  static constexpr int kSmallSize = 24;
  // Repetitions per candidate, and the time the calibration of one group may take (a candidate
  // stops repeating once its share is spent, but always runs once).
  static constexpr int kRepetitions = 5;
  static constexpr double kBudgetSeconds = 0.02;

  // `candidates` in order of preference on ties; the first must be dense-small (the small and
  // fallback choice). Throws InputError when empty.
  explicit AutoSolver(std::vector<AutoCandidate> candidates);

  // The chosen backend's name, "auto" before a large group's first Factorise.
  std::string name() const override;
  void Analyse(const SparsityPattern& pattern) override;
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override;
  void SetThreads(int threads) override;

  const BackendDecision& decision() const { return decision_; }

 private:
  void Calibrate(std::span<const double> values);
  void Choose(std::size_t candidate);

  std::vector<AutoCandidate> candidates_;
  std::vector<std::unique_ptr<LinearSolver>> analysed_;  // per candidate; null when it failed
  std::unique_ptr<LinearSolver> chosen_;
  std::vector<double> rhs_;  // calibration right-hand side
  int threads_ = 1;
  double analyse_seconds_ = 0.0;
  BackendDecision decision_;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_AUTO_SOLVER_H_
