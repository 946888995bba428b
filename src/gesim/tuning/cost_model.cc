#include "gesim/tuning/cost_model.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace gesim::tuning {

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Linear through (x0, y0), (x1, y1), evaluated at x.
double Line(double x0, double y0, double x1, double y1, double x) {
  return x1 == x0 ? y0 : y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

// Dense work costs the same whatever the zeros: multiply and add always, and the factorisation
// and solve of the dense LAPACK-style and GPU backends (dense-small replays a sparse
// elimination, so it is not one of them).
bool SparsityInvariant(const std::string& routine, const std::string& backend) {
  if (routine == "multiply" || routine == "add") return true;
  if (routine != "factorisation" && routine != "solve") return false;
  return backend == "dense-lapack" || backend == "dense-blis" || backend.rfind("gpu-", 0) == 0;
}

// The one curve of a sparsity-invariant routine.
constexpr int kAnySparsity = -1;

}  // namespace

double CostModel::NominalExponent(const std::string& routine) {
  if (routine == "factorisation" || routine == "multiply") return 3.0;
  if (routine == "solve" || routine == "add") return 2.0;
  return 1.0;
}

CostModel CostModel::Fit(const std::vector<store::TrainingSample>& samples) {
  // The times per key, sparsity and size.
  std::map<Key, std::map<int, std::map<int, std::vector<double>>>> raw;
  CostModel model;
  for (const auto& s : samples) {
    if (!(s.seconds > 0.0) || !std::isfinite(s.seconds) || s.size < 1) continue;
    const std::string pattern = s.pattern.empty() ? "random" : s.pattern;
    raw[{s.routine, s.backend, pattern, std::max(1, s.implicit_threads), std::max(1, s.concurrent)}]
       [s.sparsity][s.size]
           .push_back(s.seconds);
    ++model.sample_count_;
  }
  for (auto& [key, by_sparsity] : raw) {
    const bool pooled = SparsityInvariant(std::get<0>(key), std::get<1>(key));
    // One point: the least disturbed of its samples (separate jobs measuring the same call;
    // a disturbance only ever adds time). A pooled curve then takes the median over sparsities.
    std::map<int, std::map<int, std::vector<double>>> points;  // curve sparsity -> size -> times
    for (auto& [sparsity, by_size] : by_sparsity) {
      for (auto& [size, times] : by_size) {
        points[pooled ? kAnySparsity : sparsity][size].push_back(
            *std::min_element(times.begin(), times.end()));
      }
    }
    Curves& curves = model.curves_[key];
    for (auto& [sparsity, by_size] : points) {
      auto& curve = curves[sparsity];
      for (auto& [size, times] : by_size) {
        curve.emplace_back(std::log(static_cast<double>(size)), std::log(Median(times)));
      }
    }
  }
  return model;
}

double CostModel::EvaluateSize(const std::string& routine,
                               const std::vector<std::pair<double, double>>& c,
                               double log_size) const {
  if (c.size() == 1) return c[0].second + NominalExponent(routine) * (log_size - c[0].first);
  // The segment around log_size, or the end segment beyond the trained sizes.
  std::size_t k = 1;
  while (k + 1 < c.size() && c[k].first < log_size) ++k;
  return Line(c[k - 1].first, c[k - 1].second, c[k].first, c[k].second, log_size);
}

double CostModel::EvaluateCurves(const std::string& routine, const Curves& curves, int size,
                                 int sparsity) const {
  const double log_size = std::log(static_cast<double>(size));
  if (curves.size() == 1) return std::exp(EvaluateSize(routine, curves.begin()->second, log_size));
  // The two trained sparsities around `sparsity`, or the end pair beyond them.
  auto hi = curves.lower_bound(sparsity);
  if (hi != curves.end() && hi->first == sparsity) {
    return std::exp(EvaluateSize(routine, hi->second, log_size));
  }
  if (hi == curves.begin()) ++hi;
  if (hi == curves.end()) --hi;
  auto lo = std::prev(hi);
  const double t_lo = std::exp(EvaluateSize(routine, lo->second, log_size));
  const double t_hi = std::exp(EvaluateSize(routine, hi->second, log_size));
  const double t = Line(lo->first, t_lo, hi->first, t_hi, sparsity);
  const double nearest = sparsity < lo->first ? t_lo : sparsity > hi->first ? t_hi : 0.0;
  return std::max(t, 0.1 * nearest);
}

std::optional<double> CostModel::Predict(const RoutineQuery& q) const {
  const int threads = std::max(1, q.implicit_threads);
  if (q.size < 1) return std::nullopt;
  // The patterns trained for (routine, backend, I): the query's first, then random, then any.
  std::vector<std::string> patterns;
  for (const auto& [key, curves] : curves_) {
    if (std::get<0>(key) == q.routine && std::get<1>(key) == q.backend &&
        std::get<3>(key) == threads &&
        std::find(patterns.begin(), patterns.end(), std::get<2>(key)) == patterns.end()) {
      patterns.push_back(std::get<2>(key));
    }
  }
  if (patterns.empty()) return std::nullopt;
  std::string pattern = patterns.front();
  for (const char* wanted : {"random", q.pattern.c_str()}) {
    if (std::find(patterns.begin(), patterns.end(), wanted) != patterns.end()) pattern = wanted;
  }
  // The trained concurrencies of that curve family.
  std::vector<int> concurrencies;
  for (const auto& [key, curves] : curves_) {
    if (std::get<0>(key) == q.routine && std::get<1>(key) == q.backend &&
        std::get<2>(key) == pattern && std::get<3>(key) == threads) {
      concurrencies.push_back(std::get<4>(key));
    }
  }
  const int c = std::max(1, q.concurrent);
  auto at = [&](int concurrent) {
    return EvaluateCurves(q.routine,
                          curves_.at({q.routine, q.backend, pattern, threads, concurrent}), q.size,
                          q.sparsity);
  };
  // concurrencies is ascending (map order on the last key element).
  if (c <= concurrencies.front()) return at(concurrencies.front());
  if (c >= concurrencies.back()) return at(concurrencies.back());
  const auto hi = std::lower_bound(concurrencies.begin(), concurrencies.end(), c);
  if (*hi == c) return at(c);
  const int lo = *std::prev(hi);
  return std::exp(Line(lo, std::log(at(lo)), *hi, std::log(at(*hi)), c));
}

std::string CostModel::Missing(const RoutineQuery& q) const {
  std::set<std::string> trained;
  for (const auto& [key, curves] : curves_) {
    if (std::get<0>(key) == q.routine) {
      trained.insert(std::get<1>(key) + " I=" + std::to_string(std::get<3>(key)));
    }
  }
  std::string text = "no training samples for " + q.routine + " on " + q.backend +
                     " with I=" + std::to_string(std::max(1, q.implicit_threads));
  if (trained.empty()) return text + " (no " + q.routine + " samples at all)";
  text += "; trained:";
  for (const auto& t : trained) text += " " + t + ",";
  text.pop_back();
  return text;
}

}  // namespace gesim::tuning
