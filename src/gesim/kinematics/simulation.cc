#include "gesim/kinematics/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <unordered_map>

#include "gesim/kinematics/system_data.h"
#include "gesim/linalg/dense_lu.h"
#include "gesim/linalg/dense_qr.h"

namespace gesim::kinematics {

namespace {

// Newton iterations allowed when assembling from the initial guesses, which may be rough and
// whose steps are limited (below).
constexpr int kMinInitialIterations = 100;

// A Newton step's rounding floor relative to the coordinate it changes: steps this small cannot be
// told from the rounding of q itself, whatever the tolerances.
constexpr double kRoundingFloor = 8.0 * std::numeric_limits<double>::epsilon();

// A step that stopped shrinking (more than half the previous one) at this size relative to the
// coordinate scales is rounding noise of the solve, not progress: the group has converged as far
// as its conditioning allows.
constexpr double kStagnationStep = 1e-11;

// Assembly from the initial guesses: the longest step, relative to the coordinate scales (a tenth
// of the mechanism's size for points, of the vector's length for vectors), and the smallest
// damping factor tried before giving up.
constexpr double kMaxAssemblyStep = 0.1;

// The largest curvature (||J^-1|| ||Phi''|| in the coordinates' scales) the quadratic shortcut
// of the step test assumes: a step below sqrt(relativeTolerance / kCurvatureBound) of the
// scales ends the iteration without the next solve.
constexpr double kCurvatureBound = 1e3;

// A residual this small relative to the size of each equation's terms is rounding.
constexpr double kRoundingResidual = 32.0 * std::numeric_limits<double>::epsilon();

// A group with redundant equations whose residual, relative to the size of each equation's
// terms, exceeds this after convergence has equations that are no longer consistent.
constexpr double kInconsistent = 1e-8;
constexpr double kMinDamping = 1.0 / 65536.0;

// The untimed twin of RoutineTimer: SolveGroup is compiled twice, so the untimed path (Step,
// the benchmarks) carries no clock reads and no branches for timing.
struct NoTimer {
  NoTimer(RoutineTimes*, Routine) {}
};
template <bool kTimed>
using SectionTimer = std::conditional_t<kTimed, RoutineTimer, NoTimer>;

}  // namespace

struct GroupState {
  std::unique_ptr<linalg::LinearSolver> solver;
  std::vector<double> jacobian;  // nnz + 1: the last entry absorbs terms of non-own coordinates
  std::vector<double> rhs;
  std::vector<double> base;   // ConstantPart
  std::vector<double> delta;  // the Newton step while a damped assembly tries fractions of it
  std::vector<double> start;  // the own unknowns where that step starts
  std::vector<double> row_value, row_size;  // Phi_r and the size of its terms (RowSizes)
  int sign = 0;  // determinant sign at the last converged step; 0 before the first
};

class SimulationState {
 public:
  SimulationState(const SystemData& d, const SolverFactory& solvers) : d_(d) {
    const int n = d.dimension;
    q.assign(n + 1, 0.0);
    qd.assign(n + 1, 0.0);
    qdd.assign(n + 1, 0.0);
    q[n] = 1.0;  // the sentinel coordinate
    slots.assign(d.slots.size(), Jet{});
    groups.resize(d.groups.size());
    stats.assign(d.groups.size(), GroupStats{});
    for (size_t g = 0; g < d.groups.size(); ++g) {
      GroupState& gs = groups[g];
      const linalg::SparsityPattern& pattern = d.group_data[g].pattern;
      if (pattern.rows != pattern.cols) {
        // Redundant constraints: only a rank-revealing least-squares solver applies.
        gs.solver = std::make_unique<linalg::DenseQr>();
      } else if (solvers) {
        gs.solver = solvers(d.groups[g], pattern);
      } else {
        gs.solver = std::make_unique<linalg::DenseLu>();
      }
      gs.solver->Analyse(pattern);
      gs.jacobian.assign(pattern.nonzeros() + 1, 0.0);
      gs.rhs.assign(d.groups[g].equations.size(), 0.0);
      gs.base.assign(d.groups[g].equations.size(), 0.0);
      gs.row_value.assign(pattern.rows, 0.0);
      gs.row_size.assign(pattern.rows, 0.0);
      gs.delta.assign(d.groups[g].unknowns.size(), 0.0);
      gs.start.assign(d.groups[g].unknowns.size(), 0.0);
    }
    const model::Settings& s = d.model.settings;
    dt = s.t_incr.value;
    steps = dt > 0.0 ? static_cast<int>(std::lround(s.t_end.value / dt)) : 0;
    res_tol = s.residual_tolerance.value;
    quadratic_step = std::sqrt(s.relative_tolerance.value / kCurvatureBound);
    max_iterations = s.max_iterations;
    scale = CoordinateScales(d);
    inverse_scale.resize(scale.size());
    step_threshold.resize(scale.size());
    for (size_t c = 0; c < scale.size(); ++c) {
      inverse_scale[c] = 1.0 / scale[c];
      step_threshold[c] = s.relative_tolerance.value * scale[c] + s.absolute_tolerance.value;
    }
  }

  // The size each coordinate is measured against, so that the step test means the same whatever
  // the model's units. A point coordinate: the size of its group's part of the mechanism (the
  // diagonal of the box around the points its group's equations use: its own, its predecessors'
  // and fixed ones), or of the whole mechanism when that box is empty (a group of one point
  // driven alone). Local, not global, so that one loop of a long chain is not measured against the
  // whole chain's length. A vector coordinate: the vector's length at its initial guess. Index
  // `dimension` (the sentinel) has scale 1.
  static std::vector<double> CoordinateScales(const SystemData& d) {
    std::vector<char> is_point(d.coordinates.size() + 1, 0);
    {
      std::unordered_map<std::string, bool> point;
      for (const model::Point& p : d.model.points) point[p.name] = true;
      for (size_t c = 0; c < d.coordinates.size(); ++c) {
        is_point[c] = point.count(d.coordinates[c].element) ? 1 : 0;
      }
    }
    const auto box_diagonal = [&](const auto& coordinates) {
      constexpr double kInf = std::numeric_limits<double>::infinity();
      double low[3] = {kInf, kInf, kInf}, high[3] = {-kInf, -kInf, -kInf};
      for (int c : coordinates) {
        if (c < 0 || c >= d.dimension || !is_point[c]) continue;
        const double x = d.coordinates[c].initial;
        if (!std::isfinite(x)) continue;
        const int k = std::clamp(d.coordinates[c].axis, 0, 2);
        low[k] = std::min(low[k], x);
        high[k] = std::max(high[k], x);
      }
      double size2 = 0.0;
      for (int i = 0; i < 3; ++i) {
        if (high[i] >= low[i]) size2 += (high[i] - low[i]) * (high[i] - low[i]);
      }
      return std::sqrt(size2);
    };
    const double mechanism = MechanismSize(d);

    std::vector<double> scales(d.coordinates.size() + 1, 1.0);
    std::unordered_map<std::string, double> vector_length2;
    for (const Coordinate& c : d.coordinates) {
      if (std::isfinite(c.initial)) vector_length2[c.element] += c.initial * c.initial;
    }
    for (size_t c = 0; c < d.coordinates.size(); ++c) {
      if (!is_point[c]) {
        const double length = std::sqrt(vector_length2[d.coordinates[c].element]);
        scales[c] = length > 0.0 && std::isfinite(length) ? length : 1.0;
      } else {
        scales[c] = mechanism;  // fixed point coordinates, and groups' below
      }
    }
    std::vector<int> used;
    for (size_t g = 0; g < d.groups.size(); ++g) {
      used.clear();
      for (const auto* terms : {&d.group_data[g].terms, &d.group_data[g].squares}) {
        for (const Term& t : *terms) {
          used.push_back(t.a);
          used.push_back(t.b);
        }
      }
      const double size = box_diagonal(used);
      if (!(size > 0.0) || !std::isfinite(size)) continue;
      for (int c : d.groups[g].unknowns) {
        if (is_point[c]) scales[c] = size;
      }
    }
    return scales;
  }

  // The terms of group g that use none of its unknowns, summed (constant during its Newton
  // iterations at one time).
  void ConstantPart(int g) {
    const GroupData& gd = d_.group_data[g];
    double* __restrict base = groups[g].base.data();
    const double* __restrict x = q.data();
    const Jet* __restrict sl = slots.data();
    std::fill(groups[g].base.begin(), groups[g].base.end(), 0.0);
    const Term* terms = gd.terms.data();
    const int end = static_cast<int>(gd.terms.size());
    for (int i = gd.own1; i < end; ++i) {
      const Term& t = terms[i];
      base[t.row] += t.coef * sl[t.slot].value * x[t.a] * x[t.b];
    }
    const Term* squares = gd.squares.data();
    const int square_end = static_cast<int>(gd.squares.size());
    for (int i = gd.square_own1; i < square_end; ++i) {
      const Term& t = squares[i];
      const double dq = x[t.a] - x[t.b];
      base[t.row] += t.coef * sl[t.slot].value * dq * dq;
    }
  }

  // -Phi (into rhs) and the Jacobian of group g at the current q; returns ||Phi||_inf (NaN when
  // Phi is not finite).
  double Assemble(int g) {
    const GroupData& gd = d_.group_data[g];
    GroupState& gs = groups[g];
    double* __restrict jac = gs.jacobian.data();
    double* __restrict phi = gs.rhs.data();
    const double* __restrict base = gs.base.data();
    const double* __restrict x = q.data();
    const Jet* __restrict sl = slots.data();
    const int n = static_cast<int>(gs.rhs.size());
    std::fill(gs.jacobian.begin(), gs.jacobian.end(), 0.0);
    for (int r = 0; r < n; ++r) phi[r] = -base[r];
    const Term* terms = gd.terms.data();
    for (int i = 0; i < gd.own2; ++i) {
      const Term& t = terms[i];
      const double c = t.coef * sl[t.slot].value;
      const double xa = x[t.a], xb = x[t.b];
      phi[t.row] -= c * xa * xb;
      jac[t.ja] += c * xb;
      jac[t.jb] += c * xa;
    }
    for (int i = gd.own2; i < gd.own1; ++i) {
      const Term& t = terms[i];
      const double c = t.coef * sl[t.slot].value;
      const double xb = x[t.b];
      phi[t.row] -= c * x[t.a] * xb;
      jac[t.ja] += c * xb;
    }
    // Squares c (x_a - x_b)^2: dPhi/dx_a = 2 c d, dPhi/dx_b = -2 c d.
    const Term* squares = gd.squares.data();
    for (int i = 0; i < gd.square_own2; ++i) {
      const Term& t = squares[i];
      const double c = t.coef * sl[t.slot].value;
      const double dq = x[t.a] - x[t.b];
      const double g2 = 2.0 * c * dq;
      phi[t.row] -= c * dq * dq;
      jac[t.ja] += g2;
      jac[t.jb] -= g2;
    }
    for (int i = gd.square_own2; i < gd.square_own1; ++i) {
      const Term& t = squares[i];
      const double c = t.coef * sl[t.slot].value;
      const double dq = x[t.a] - x[t.b];
      phi[t.row] -= c * dq * dq;
      jac[t.ja] += 2.0 * c * dq;
    }
    // std::max drops NaN, so a sum detects non-finite values.
    double norm = 0.0, sum = 0.0;
    for (int r = 0; r < n; ++r) {
      norm = std::max(norm, std::abs(phi[r]));
      sum += phi[r];
    }
    return std::isfinite(sum) ? norm : std::numeric_limits<double>::quiet_NaN();
  }

  // Phi_r of every row of group g at the current q into gs.row_value, and into gs.row_size the
  // size of its terms: each term's magnitude at q, or at the coordinates' scales when that is
  // larger (a term that vanishes at the solution, u.x = 0, still has the rounding of its scale).
  // What rounding alone leaves of Phi_r is a few epsilon of that size, whatever the units.
  void RowSizes(int g) {
    const GroupData& gd = d_.group_data[g];
    GroupState& gs = groups[g];
    const double* x = q.data();
    std::fill(gs.row_value.begin(), gs.row_value.end(), 0.0);
    std::fill(gs.row_size.begin(), gs.row_size.end(), 0.0);
    for (const auto* list : {&gd.terms, &gd.squares}) {
      const bool square = list == &gd.squares;
      for (const Term& t : *list) {
        const double c = t.coef * slots[t.slot].value;
        const double dq = x[t.a] - x[t.b];
        const double v = c * (square ? dq * dq : x[t.a] * x[t.b]);
        const double sized =
            std::abs(c) * (square ? scale[t.a] * scale[t.a] : scale[t.a] * scale[t.b]);
        gs.row_value[t.row] += v;
        gs.row_size[t.row] += std::max(std::abs(v), sized);
      }
    }
  }

  // The largest |Phi_r| of group g relative to its row's size (RowSizes), and ||Phi_g||_inf.
  double RelativeResidual(int g, double* norm) {
    RowSizes(g);
    const GroupState& gs = groups[g];
    double relative = 0.0;
    *norm = 0.0;
    for (size_t r = 0; r < gs.row_value.size(); ++r) {
      *norm = std::max(*norm, std::abs(gs.row_value[r]));
      if (gs.row_size[r] > 0.0) {
        relative = std::max(relative, std::abs(gs.row_value[r]) / gs.row_size[r]);
      }
    }
    return relative;
  }

  // -(dPhi/dt) with the group's own velocities zero: the velocity right-hand side.
  void VelocityRhs(int g) {
    const GroupData& gd = d_.group_data[g];
    double* __restrict r = groups[g].rhs.data();
    const double* __restrict x = q.data();
    const double* __restrict v = qd.data();
    const Jet* __restrict sl = slots.data();
    std::fill(groups[g].rhs.begin(), groups[g].rhs.end(), 0.0);
    for (const Term& t : gd.terms) {
      const Jet& s = sl[t.slot];
      const double m = x[t.a] * x[t.b];
      const double m1 = v[t.a] * x[t.b] + x[t.a] * v[t.b];
      r[t.row] -= t.coef * (s.rate * m + s.value * m1);
    }
    for (const Term& t : gd.squares) {
      const Jet& s = sl[t.slot];
      const double dq = x[t.a] - x[t.b], dv = v[t.a] - v[t.b];
      r[t.row] -= t.coef * (s.rate * dq * dq + s.value * 2.0 * dq * dv);
    }
  }

  // -(d2Phi/dt2) with the group's own accelerations zero: the acceleration right-hand side.
  void AccelerationRhs(int g) {
    const GroupData& gd = d_.group_data[g];
    double* __restrict r = groups[g].rhs.data();
    const double* __restrict x = q.data();
    const double* __restrict v = qd.data();
    const double* __restrict a = qdd.data();
    const Jet* __restrict sl = slots.data();
    std::fill(groups[g].rhs.begin(), groups[g].rhs.end(), 0.0);
    for (const Term& t : gd.terms) {
      const Jet& s = sl[t.slot];
      const double m = x[t.a] * x[t.b];
      const double m1 = v[t.a] * x[t.b] + x[t.a] * v[t.b];
      const double m2 = a[t.a] * x[t.b] + 2.0 * v[t.a] * v[t.b] + x[t.a] * a[t.b];
      r[t.row] -= t.coef * (s.accel * m + 2.0 * s.rate * m1 + s.value * m2);
    }
    for (const Term& t : gd.squares) {
      const Jet& s = sl[t.slot];
      const double dq = x[t.a] - x[t.b], dv = v[t.a] - v[t.b], da = a[t.a] - a[t.b];
      const double m = dq * dq, m1 = 2.0 * dq * dv, m2 = 2.0 * (dv * dv + dq * da);
      r[t.row] -= t.coef * (s.accel * m + 2.0 * s.rate * m1 + s.value * m2);
    }
  }

  // Positions (Newton-Raphson), then velocities and accelerations of group g; with kTimed, each
  // basic routine is timed into `times` (not null). With kDamped (the assembly from the initial
  // guesses), each Newton step is limited and damped so that the group assembles into the
  // configuration nearest its guesses rather than wherever an undamped step lands.
  template <bool kTimed, bool kDamped = false>
  StepStatus SolveGroup(int g, int iteration_limit, RoutineTimes* times) {
    using Timer = SectionTimer<kTimed>;
    const GroupInfo& info = d_.groups[g];
    GroupState& gs = groups[g];
    StepStatus st;
    st.group = g;
    st.time = time;
    st.step = step;
    const int n = static_cast<int>(info.unknowns.size());
    const int* own = info.unknowns.data();
    {
      Timer timer(times, Routine::kAssembly);
      ConstantPart(g);
    }
    double previous_step = std::numeric_limits<double>::infinity();
    for (int iter = 0;; ++iter) {
      double residual;
      {
        Timer timer(times, Routine::kAssembly);
        residual = Assemble(g);
      }
      st.residual = residual;
      st.iterations = iter;
      if (!std::isfinite(residual)) return Fail(st, StepStatus::Failure::kNonFinite);
      try {
        Timer timer(times, Routine::kFactorisation);
        gs.solver->Factorise({gs.jacobian.data(), gs.jacobian.size() - 1});
      } catch (const linalg::SingularMatrixError&) {
        return Fail(st, StepStatus::Failure::kSingularJacobian);
      } catch (const linalg::NonFiniteInputError&) {
        return Fail(st, StepStatus::Failure::kNonFinite);
      }
      // An exact solution (or one within an absolute residual tolerance the model asks for)
      // needs no step: the factorisation belongs to the solution.
      if (residual <= res_tol) break;
      // Quadratic convergence: after a step this small the next one would be about its square
      // (times the group's curvature, bounded by kCurvatureBound), far below the tolerance. The
      // factorisation is at the result itself, and the step it would cost is saved: time
      // stepping from the predictor then costs what a residual test did.
      if constexpr (!kDamped) {
        if (previous_step <= quadratic_step) break;
      }
      // Slow convergence (a configuration near a singular one converges linearly): a residual
      // at the rounding of every equation's own terms is as converged as q can be. Not tested
      // before, where the step test decides at no extra cost.
      if (iter >= 2) {
        double norm = 0.0;
        if (RelativeResidual(g, &norm) <= kRoundingResidual) break;
      }
      if (iter >= iteration_limit) return Fail(st, StepStatus::Failure::kNoConvergence);
      {
        Timer timer(times, Routine::kSolve);
        gs.solver->Solve(gs.rhs);
      }
      // Converged when the step is below the tolerance of every coordinate (relative to its
      // scale: the criterion does not depend on the model's units) or at the rounding of q.
      // The step is still taken, so that the result is one quadratic step past the tolerance;
      // the factorisation at the point it starts from serves the velocity and acceleration
      // solves, whose Jacobian then differs from the one at the result by that tiny step only.
      bool small = true;
      double scaled = 0.0, sum = 0.0;
      if constexpr (kDamped) {
        for (int k = 0; k < n; ++k) {
          const double dq = gs.rhs[k];
          const int c = own[k];
          small = small && std::abs(dq) <= step_threshold[c] + kRoundingFloor * std::abs(q[c]);
          scaled = std::max(scaled, std::abs(dq) * inverse_scale[c]);
          sum += dq;
        }
        if (!std::isfinite(sum)) return Fail(st, StepStatus::Failure::kNonFinite);
        if (!small && !DampedStep(g, scaled)) {
          return Fail(st, StepStatus::Failure::kNoConvergence);
        }
        if (small) {
          for (int k = 0; k < n; ++k) q[own[k]] += gs.rhs[k];
        }
      } else {
        for (int k = 0; k < n; ++k) {
          const double dq = gs.rhs[k];
          const int c = own[k];
          const double x = q[c] + dq;
          q[c] = x;
          small = small && std::abs(dq) <= step_threshold[c] + kRoundingFloor * std::abs(x);
          scaled = std::max(scaled, std::abs(dq) * inverse_scale[c]);
          sum += dq;
        }
        if (!std::isfinite(sum)) return Fail(st, StepStatus::Failure::kNonFinite);
      }
      st.iterations = iter + 1;
      const bool converged = small || (scaled <= kStagnationStep && scaled > 0.5 * previous_step);
      if (converged) {
        // The assembly (once per run) refactorises at the result itself, so that the initial
        // velocities and accelerations owe nothing to the last step.
        if constexpr (kDamped) {
          st.residual = Assemble(g);
          if (!std::isfinite(st.residual)) return Fail(st, StepStatus::Failure::kNonFinite);
          try {
            gs.solver->Factorise({gs.jacobian.data(), gs.jacobian.size() - 1});
          } catch (const linalg::SingularMatrixError&) {
            return Fail(st, StepStatus::Failure::kSingularJacobian);
          } catch (const linalg::NonFiniteInputError&) {
            return Fail(st, StepStatus::Failure::kNonFinite);
          }
        }
        break;
      }
      previous_step = scaled;
    }
    if (gs.rhs.size() > static_cast<size_t>(n)) {
      // Redundant equations are satisfied by the least-squares solution only while they stay
      // dependent: a residual that is not rounding means the mechanism left that family.
      if (RelativeResidual(g, &st.residual) > kInconsistent) {
        return Fail(st, StepStatus::Failure::kInconsistent);
      }
    }
    GroupStats& gst = stats[g];
    gst.last_iterations = st.iterations;
    gst.total_iterations += st.iterations;
    gst.max_residual = std::max(gst.max_residual, st.residual);

    try {
      // Velocities: J qd_own = -(dPhi/dt with qd_own = 0).
      for (int k = 0; k < n; ++k) qd[own[k]] = 0.0;
      {
        Timer timer(times, Routine::kAssembly);
        VelocityRhs(g);
      }
      {
        Timer timer(times, Routine::kSolve);
        gs.solver->Solve(gs.rhs);
      }
      for (int k = 0; k < n; ++k) qd[own[k]] = gs.rhs[k];
      // Accelerations: J qdd_own = -(d2Phi/dt2 with qdd_own = 0).
      for (int k = 0; k < n; ++k) qdd[own[k]] = 0.0;
      {
        Timer timer(times, Routine::kAssembly);
        AccelerationRhs(g);
      }
      {
        Timer timer(times, Routine::kSolve);
        gs.solver->Solve(gs.rhs);
      }
      for (int k = 0; k < n; ++k) qdd[own[k]] = gs.rhs[k];
    } catch (const linalg::NonFiniteInputError&) {
      return Fail(st, StepStatus::Failure::kNonFinite);
    }

    const int sign = gs.solver->DeterminantSign();
    const bool flipped = gs.sign != 0 && sign != gs.sign;
    gs.sign = sign;
    if (flipped) return Fail(st, StepStatus::Failure::kBranchFlip);
    return st;
  }

  // Takes a fraction of the Newton step gs.rhs (whose largest entry relative to its coordinate's
  // scale is `scaled`) from the own unknowns of group g: at most kMaxAssemblyStep, and halved until
  // the natural monotonicity test holds, i.e. the simplified Newton step at the new point (with
  // the Jacobian factorised at the old one) is shorter than the step itself (Deuflhard's
  // affine-invariant damping: it does not depend on how the equations are scaled). Returns false
  // when no fraction down to kMinDamping passes; q is then where the step started.
  bool DampedStep(int g, double scaled) {
    GroupState& gs = groups[g];
    const std::vector<int>& own = d_.groups[g].unknowns;
    const int n = static_cast<int>(own.size());
    for (int k = 0; k < n; ++k) {
      gs.delta[k] = gs.rhs[k];
      gs.start[k] = q[own[k]];
    }
    for (double lambda = std::min(1.0, kMaxAssemblyStep / scaled); lambda >= kMinDamping;
         lambda *= 0.5) {
      for (int k = 0; k < n; ++k) q[own[k]] = gs.start[k] + lambda * gs.delta[k];
      if (!std::isfinite(Assemble(g))) continue;
      gs.solver->Solve(gs.rhs);
      double simplified = 0.0;
      for (int k = 0; k < n; ++k) {
        simplified = std::max(simplified, std::abs(gs.rhs[k]) * inverse_scale[own[k]]);
      }
      if (simplified <= (1.0 - 0.25 * lambda) * scaled) return true;
    }
    for (int k = 0; k < n; ++k) q[own[k]] = gs.start[k];
    return false;
  }

  StepStatus Fail(StepStatus st, StepStatus::Failure f) {
    st.failure = f;
    GroupStats& gst = stats[st.group];
    gst.failures++;
    // A branch flip is found after convergence, whose iterations are already counted.
    if (f != StepStatus::Failure::kBranchFlip) {
      gst.last_iterations = st.iterations;
      gst.total_iterations += st.iterations;
    }
    return st;
  }

  // Solves every group in topological order at the current time; `assembly` damps the steps
  // (the assembly from the initial guesses).
  StepStatus SolveAll(int iteration_limit, bool evaluate_slots, bool assembly = false) {
    if (evaluate_slots) d_.EvaluateSlots(time, slots.data());
    StepStatus first;  // on success: the largest iteration count and residual over the groups
    first.time = time;
    first.step = step;
    for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
      StepStatus st = assembly ? SolveGroup<false, true>(g, iteration_limit, nullptr)
                               : SolveGroup<false>(g, iteration_limit, nullptr);
      if (st.ok()) {
        if (first.ok()) {
          first.iterations = std::max(first.iterations, st.iterations);
          first.residual = std::max(first.residual, st.residual);
        }
        continue;
      }
      // A branch flip still leaves a solution: finish the step, then report it.
      if (st.failure != StepStatus::Failure::kBranchFlip) return st;
      if (first.ok()) first = st;
    }
    return first;
  }

  const SystemData& d_;
  std::vector<double> q, qd, qdd;  // dimension + 1 (sentinel)
  std::vector<Jet> slots;
  std::vector<GroupState> groups;
  std::vector<GroupStats> stats;
  double time = 0.0;
  int step = 0;
  double dt = 0.0;
  int steps = 0;
  double res_tol = 0.0;
  double quadratic_step = 0.0;         // sqrt(relativeTolerance / kCurvatureBound)
  std::vector<double> scale;           // per coordinate (and the sentinel): CoordinateScales
  std::vector<double> inverse_scale;   // 1 / scale
  std::vector<double> step_threshold;  // relativeTolerance * scale + absoluteTolerance
  int max_iterations = 0;
};

std::string StepStatus::Describe(const System& system) const {
  std::string where;
  if (group >= 0 && group < static_cast<int>(system.groups().size())) {
    where = "group '" + system.groups()[group].name + "' ";
  }
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "at t = %.9g (step %d): ", time, step);
  where += buffer;
  switch (failure) {
    case Failure::kNone:
      std::snprintf(buffer, sizeof buffer, "converged after %d iterations, residual %.3g",
                    iterations, residual);
      break;
    case Failure::kSingularJacobian:
      std::snprintf(buffer, sizeof buffer,
                    "singular Jacobian after %d iterations, residual %.3g (a singular "
                    "configuration, or dependent equations)",
                    iterations, residual);
      break;
    case Failure::kNoConvergence:
      std::snprintf(buffer, sizeof buffer, "no convergence after %d iterations, residual %.3g",
                    iterations, residual);
      break;
    case Failure::kBranchFlip:
      std::snprintf(buffer, sizeof buffer,
                    "jumped to another assembly branch (the sign of the Jacobian's determinant "
                    "changed), residual %.3g",
                    residual);
      break;
    case Failure::kNonFinite:
      std::snprintf(buffer, sizeof buffer, "NaN or Inf after %d iterations, residual %.3g",
                    iterations, residual);
      break;
    case Failure::kInconsistent:
      std::snprintf(buffer, sizeof buffer,
                    "its redundant equations cannot all hold (least-squares residual %.3g after "
                    "%d iterations): the mechanism left the configurations where they are "
                    "dependent, or they conflict",
                    residual, iterations);
      break;
  }
  return where + buffer;
}

double MechanismSize(const SystemData& d) {
  std::unordered_map<std::string, bool> is_point;
  for (const model::Point& p : d.model.points) is_point[p.name] = true;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double low[3] = {kInf, kInf, kInf}, high[3] = {-kInf, -kInf, -kInf}, largest = 0.0;
  for (const Coordinate& c : d.coordinates) {
    if (!is_point[c.element] || !std::isfinite(c.initial)) continue;
    const int k = std::clamp(c.axis, 0, 2);
    low[k] = std::min(low[k], c.initial);
    high[k] = std::max(high[k], c.initial);
    largest = std::max(largest, std::abs(c.initial));
  }
  double size2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (high[k] >= low[k]) size2 += (high[k] - low[k]) * (high[k] - low[k]);
  }
  const double size = std::sqrt(size2);
  if (size > 0.0 && std::isfinite(size)) return size;
  return largest > 0.0 && std::isfinite(largest) ? largest : 1.0;
}

const linalg::SparsityPattern& JacobianPattern(const System& system, int group) {
  return system.data().group_data.at(static_cast<size_t>(group)).pattern;
}

Simulation::Simulation(const System& system, const SolverFactory& solvers)
    : system_(system), state_(std::make_unique<SimulationState>(system.data(), solvers)) {}

Simulation::~Simulation() = default;

StepStatus Simulation::Initialise() {
  SimulationState& s = *state_;
  const SystemData& d = system_.data();
  for (int c = 0; c < d.dimension; ++c) s.q[c] = d.coordinates[c].initial;
  std::fill(s.qd.begin(), s.qd.end(), 0.0);
  std::fill(s.qdd.begin(), s.qdd.end(), 0.0);
  s.time = 0.0;
  s.step = 0;
  for (auto& g : s.groups) g.sign = 0;
  for (auto& st : s.stats) st = GroupStats{};
  return s.SolveAll(std::max(s.max_iterations, kMinInitialIterations), /*evaluate_slots=*/true,
                    /*assembly=*/true);
}

void Simulation::BeginStep() {
  SimulationState& s = *state_;
  s.step += 1;
  s.time = s.step * s.dt;
  // Predictor: q + qd dt + qdd dt^2 / 2 (fixed coordinates have zero rates).
  const int n = system_.data().dimension;
  const double h = s.dt, h2 = 0.5 * s.dt * s.dt;
  for (int c = 0; c < n; ++c) s.q[c] += s.qd[c] * h + s.qdd[c] * h2;
  system_.data().EvaluateSlots(s.time, s.slots.data());
}

StepStatus Simulation::SolveGroup(int group, RoutineTimes* times) {
  SimulationState& s = *state_;
  return times != nullptr ? s.SolveGroup<true>(group, s.max_iterations, times)
                          : s.SolveGroup<false>(group, s.max_iterations, nullptr);
}

StepStatus Simulation::Step() {
  BeginStep();
  return state_->SolveAll(state_->max_iterations, /*evaluate_slots=*/false);
}

double Simulation::time() const { return state_->time; }
int Simulation::step() const { return state_->step; }
int Simulation::step_count() const { return state_->steps; }

const linalg::LinearSolver& Simulation::solver(int group) const {
  return *state_->groups.at(static_cast<size_t>(group)).solver;
}

std::span<const double> Simulation::positions() const {
  return {state_->q.data(), state_->q.size() - 1};
}
std::span<const double> Simulation::velocities() const {
  return {state_->qd.data(), state_->qd.size() - 1};
}
std::span<const double> Simulation::accelerations() const {
  return {state_->qdd.data(), state_->qdd.size() - 1};
}

namespace {

struct Vec3Jet {
  double v[3] = {0, 0, 0}, d[3] = {0, 0, 0}, dd[3] = {0, 0, 0};
};

Vec3Jet OperandJet(const OperandData& o, const SimulationState& s, int dim) {
  Vec3Jet r;
  for (int k = 0; k < dim; ++k) {
    r.v[k] = s.q[o.to[k]];
    r.d[k] = s.qd[o.to[k]];
    r.dd[k] = s.qdd[o.to[k]];
    if (o.from[k] >= 0) {
      r.v[k] -= s.q[o.from[k]];
      r.d[k] -= s.qd[o.from[k]];
      r.dd[k] -= s.qdd[o.from[k]];
    }
  }
  return r;
}

double Dot(const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }
void Cross(const double* x, const double* y, double* out) {
  out[0] = x[1] * y[2] - x[2] * y[1];
  out[1] = x[2] * y[0] - x[0] * y[2];
  out[2] = x[0] * y[1] - x[1] * y[0];
}

// Jet of the product x . y.
Jet DotJet(const Vec3Jet& x, const Vec3Jet& y) {
  return {Dot(x.v, y.v), Dot(x.d, y.v) + Dot(x.v, y.d),
          Dot(x.dd, y.v) + 2.0 * Dot(x.d, y.d) + Dot(x.v, y.dd)};
}

// Jet of |x| from the jet of x . x.
Jet NormJet(const Vec3Jet& x) {
  const Jet s = DotJet(x, x);
  const double n = std::sqrt(s.value);
  const double d = 0.5 * s.rate / n;
  const double dd = (0.5 * s.accel - d * d) / n;
  return {n, d, dd};
}

// Jet of atan2(s, c).
Jet Atan2Jet(const Jet& s, const Jet& c) {
  const double den = s.value * s.value + c.value * c.value;
  const double num = c.value * s.rate - s.value * c.rate;
  const double num1 = c.value * s.accel - s.value * c.accel;
  const double den1 = 2.0 * (s.value * s.rate + c.value * c.rate);
  return {std::atan2(s.value, c.value), num / den, (num1 * den - num * den1) / (den * den)};
}

}  // namespace

void Simulation::EvaluateOutputs(std::span<double> value, std::span<double> rate,
                                 std::span<double> acceleration) const {
  const SystemData& d = system_.data();
  const SimulationState& s = *state_;
  const int dim = d.space;
  for (size_t i = 0; i < d.outputs.size(); ++i) {
    const OutputData& o = d.outputs[i];
    Jet j;
    switch (o.kind) {
      case model::Output::Kind::kCoordinate:
        j = {s.q[o.coordinate], s.qd[o.coordinate], s.qdd[o.coordinate]};
        break;
      case model::Output::Kind::kDistance:
        j = NormJet(OperandJet(o.b, s, dim));
        break;
      case model::Output::Kind::kAngle: {
        const Vec3Jet a = OperandJet(o.a, s, dim), b = OperandJet(o.b, s, dim);
        const Jet c = DotJet(a, b);
        Vec3Jet w;  // a x b and its derivatives
        double t1[3], t2[3], t3[3];
        Cross(a.v, b.v, w.v);
        Cross(a.d, b.v, t1);
        Cross(a.v, b.d, t2);
        for (int k = 0; k < 3; ++k) w.d[k] = t1[k] + t2[k];
        Cross(a.dd, b.v, t1);
        Cross(a.d, b.d, t2);
        Cross(a.v, b.dd, t3);
        for (int k = 0; k < 3; ++k) w.dd[k] = t1[k] + 2.0 * t2[k] + t3[k];
        // Planar: the signed z component; spatial: the unsigned |a x b|.
        const Jet sn = dim == 2 ? Jet{w.v[2], w.d[2], w.dd[2]} : NormJet(w);
        j = Atan2Jet(sn, c);
        break;
      }
    }
    value[i] = j.value;
    rate[i] = j.rate;
    acceleration[i] = j.accel;
  }
}

double Simulation::ConstraintResidual() const {
  const SystemData& d = system_.data();
  const SimulationState& s = *state_;
  double worst = 0.0;
  for (const auto& terms : d.equation_terms) {
    double phi = 0.0;
    for (const RawTerm& t : terms) phi += RawTermValue(t, s.slots[t.slot].value, s.q.data());
    worst = std::max(worst, std::abs(phi));
  }
  return worst;
}

const std::vector<GroupStats>& Simulation::group_stats() const { return state_->stats; }

}  // namespace gesim::kinematics
