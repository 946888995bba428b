#include "gesim/linalg/auto_solver.h"

#include <limits>
#include <stdexcept>
#include <utility>

#include "gesim/core/clock.h"
#include "gesim/core/error.h"

namespace gesim::linalg {

AutoSolver::AutoSolver(std::vector<AutoCandidate> candidates) : candidates_(std::move(candidates)) {
  if (candidates_.empty()) throw InputError("backend auto: no candidate backends");
}

std::string AutoSolver::name() const { return chosen_ ? chosen_->name() : kAutoBackend; }

void AutoSolver::Analyse(const SparsityPattern& pattern) {
  chosen_.reset();
  analysed_.clear();
  decision_ = BackendDecision{};
  if (pattern.rows <= kSmallSize || candidates_.size() == 1) {
    chosen_ = candidates_.front().factory();
    chosen_->SetThreads(threads_);
    chosen_->Analyse(pattern);
    decision_.backend = chosen_->name();
    decision_.reason = "small";
    return;
  }
  // Each candidate's symbolic analysis once; the chosen one keeps its own.
  const auto start = SteadyClock::now();
  analysed_.resize(candidates_.size());
  // dense-small takes every square pattern: its failure is the pattern's, and propagates.
  analysed_.front() = candidates_.front().factory();
  analysed_.front()->SetThreads(threads_);
  analysed_.front()->Analyse(pattern);
  for (std::size_t c = 1; c < candidates_.size(); ++c) {
    try {
      std::unique_ptr<LinearSolver> solver = candidates_[c].factory();
      solver->SetThreads(threads_);
      solver->Analyse(pattern);
      analysed_[c] = std::move(solver);
    } catch (const Error&) {
      analysed_[c].reset();  // a backend that cannot take this pattern is no candidate
    }
  }
  rhs_.assign(static_cast<std::size_t>(pattern.rows), 0.0);
  analyse_seconds_ = SecondsSince(start);
}

void AutoSolver::Calibrate(std::span<const double> values) {
  const auto start = SteadyClock::now();
  const double share = kBudgetSeconds / static_cast<double>(candidates_.size());
  std::vector<CandidateTime> times(candidates_.size());
  std::size_t best = candidates_.size();
  for (std::size_t c = 0; c < candidates_.size(); ++c) {
    CandidateTime& t = times[c];
    t.backend = candidates_[c].name;
    t.solve_seconds = std::numeric_limits<double>::infinity();
    if (!analysed_[c]) {
      t.failed = true;
      continue;
    }
    const auto candidate_start = SteadyClock::now();
    try {
      for (int r = 0; r < kRepetitions; ++r) {
        for (std::size_t i = 0; i < rhs_.size(); ++i) rhs_[i] = 1.0 + static_cast<double>(i % 7);
        const auto rep_start = SteadyClock::now();
        analysed_[c]->Factorise(values);
        analysed_[c]->Solve(rhs_);
        const double seconds = SecondsSince(rep_start);
        if (seconds < t.solve_seconds) t.solve_seconds = seconds;
        ++t.repetitions;
        if (SecondsSince(candidate_start) > share) break;
      }
    } catch (const Error&) {
      t.failed = true;  // any refusal of these values (singular, a library's limit) drops it
    }
    if (t.failed) continue;
    if (best == candidates_.size() || t.solve_seconds < times[best].solve_seconds) best = c;
  }
  // Nothing factorised these values: dense-small stays, for good, so that no later step
  // calibrates (and allocates) inside the time-step loop; its Factorise reports why.
  decision_.reason = best == candidates_.size() ? "fallback" : "calibrated";
  decision_.candidates = std::move(times);
  decision_.calibration_seconds = analyse_seconds_ + SecondsSince(start);
  Choose(best == candidates_.size() ? 0 : best);
}

void AutoSolver::Choose(std::size_t candidate) {
  chosen_ = std::move(analysed_[candidate]);
  analysed_.clear();  // the others' factors are freed now, before the time-step loop
  analysed_.shrink_to_fit();
  rhs_.clear();
  rhs_.shrink_to_fit();
  decision_.backend = chosen_->name();
}

void AutoSolver::Factorise(std::span<const double> values) {
  if (!chosen_) Calibrate(values);
  chosen_->Factorise(values);
}

void AutoSolver::Solve(std::span<double> rhs, int count) const {
  if (!chosen_) throw std::logic_error("backend auto: Solve() before a successful Factorise()");
  chosen_->Solve(rhs, count);
}

int AutoSolver::DeterminantSign() const {
  if (!chosen_) throw std::logic_error("backend auto: DeterminantSign() before Factorise()");
  return chosen_->DeterminantSign();
}

void AutoSolver::SetThreads(int threads) {
  threads_ = threads;
  if (chosen_) chosen_->SetThreads(threads);
  for (auto& s : analysed_) {
    if (s) s->SetThreads(threads);
  }
}

}  // namespace gesim::linalg
