#include "gesim/kinematics/model_check_numeric.h"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system_data.h"
#include "gesim/linalg/dense_lu.h"

namespace gesim::kinematics {

namespace {

// Rows whose norm after projection on the earlier rows falls below this fraction of their own
// norm are linearly dependent on them.
constexpr double kDependence = 1e-9;

Diagnostic Error(int line, const std::string& element, const std::string& message,
                 const std::string& hint = "") {
  Diagnostic d;
  d.severity = Diagnostic::Severity::kError;
  d.line = line;
  d.element = element;
  d.message = message;
  d.hint = hint;
  return d;
}

// The shortest text that reads back as exactly x.
std::string Number(double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

std::string Count(int n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// q with the sentinel, at the initial guesses.
std::vector<double> InitialPositions(const SystemData& d) {
  std::vector<double> q(d.dimension + 1, 1.0);
  for (int c = 0; c < d.dimension; ++c) q[c] = d.coordinates[c].initial;
  return q;
}

// Every group's Jacobian at the initial guess is nonsingular: the full Jacobian (block
// triangular) is then nonsingular, so the constraint rows are independent.
bool AllGroupJacobiansRegular(const SystemData& d, const std::vector<double>& q,
                              const std::vector<Jet>& slots) {
  for (size_t g = 0; g < d.groups.size(); ++g) {
    const GroupData& gd = d.group_data[g];
    if (gd.pattern.rows != gd.pattern.cols) return false;  // redundant equations
    std::vector<double> jac(gd.pattern.nonzeros() + 1, 0.0);
    for (const Term& t : gd.terms) {
      const double c = t.coef * slots[t.slot].value;
      jac[t.ja] += c * q[t.b];
      jac[t.jb] += c * q[t.a];
    }
    for (const Term& t : gd.squares) {
      const double g2 = 2.0 * t.coef * slots[t.slot].value * (q[t.a] - q[t.b]);
      jac[t.ja] += g2;
      jac[t.jb] -= g2;
    }
    linalg::DenseLu lu;
    lu.Analyse(gd.pattern);
    try {
      lu.Factorise({jac.data(), jac.size() - 1});
    } catch (const NumericalError&) {
      return false;
    }
  }
  return true;
}

Diagnostic Warning(int line, const std::string& element, const std::string& message,
                   const std::string& hint) {
  Diagnostic d = Error(line, element, message, hint);
  d.severity = Diagnostic::Severity::kWarning;
  return d;
}

// An assembled configuration this far from the guesses (relative to the mechanism's size for a
// point, to the vector's length for a vector) may be another assembly mode than the one drawn.
constexpr double kFarFromGuess = 0.1;

// Absolute tolerances that would stop Newton-Raphson this far short of full precision, relative
// to the model's sizes, are worth a warning.
constexpr double kLooseTolerance = 1e-13;

// The equations of group g that do not hold at x (residual beyond rounding relative to the
// size of their terms), as "NAME (line N), ...", with the largest residual.
std::string UnsatisfiedEquations(const SystemData& d, const GroupInfo& g,
                                 const std::vector<double>& x, const std::vector<Jet>& slots) {
  // Each term's size at q, or at the coordinates' scales when that is larger, as the simulation
  // measures it, but with the whole mechanism's size for points (the simulation uses each
  // group's own) and 1 for vectors.
  const double size_of_points = MechanismSize(d);
  std::map<std::string, bool> is_point;
  for (const model::Point& p : d.model.points) is_point[p.name] = true;
  const auto scale = [&](int c) {
    return c < d.dimension && is_point[d.coordinates[c].element] ? size_of_points : 1.0;
  };
  std::string names;
  double largest = 0.0;
  for (int e : g.equations) {
    double phi = 0.0, size = 0.0;
    for (const RawTerm& t : d.equation_terms[e]) {
      const double v = RawTermValue(t, slots[t.slot].value, x.data());
      phi += v;
      const double c = std::abs(t.coef * slots[t.slot].value);
      size +=
          std::max(std::abs(v), c * (t.square ? scale(t.a) * scale(t.a) : scale(t.a) * scale(t.b)));
    }
    largest = std::max(largest, std::abs(phi));
    if (size > 0.0 && std::abs(phi) > 1e-8 * size) {
      names += (names.empty() ? "" : ", ") + d.equations[e].name +
               (d.equations[e].line > 0 ? " (line " + std::to_string(d.equations[e].line) + ")"
                                        : std::string());
    }
  }
  return "unsatisfied: " + (names.empty() ? std::string("none beyond rounding") : names) +
         "; largest residual " + Number(largest);
}

// Warnings for an explicit residualTolerance or absoluteTolerance that is loose for the model's
// sizes: both are absolute, so they mean a different accuracy for every choice of units.
void CheckAbsoluteTolerances(const SystemData& d, Diagnostics& out) {
  const model::Settings& s = d.model.settings;
  double shortest = MechanismSize(d);  // the smallest length the model is built from
  for (const model::Constraint& c : d.model.constraints) {
    if (c.kind == model::Constraint::Kind::kDistance && c.length.value > 0.0) {
      shortest = std::min(shortest, c.length.value);
    }
  }
  const int line = s.where.line;
  if (s.residual_tolerance.value > 0.0) {
    // A distance equation |PQ|^2 - L^2 is of size L^2, a unit vector's of size 1.
    const double size = std::min(1.0, shortest * shortest);
    const double relative = s.residual_tolerance.value / size;
    if (relative > kLooseTolerance) {
      out.push_back(
          Warning(line, "settings",
                  "residualTolerance " + Number(s.residual_tolerance.value) +
                      " is an absolute bound on ||Phi||; this model has equations of size " +
                      Number(size) + " (its shortest length is " + Number(shortest) +
                      "), so Newton-Raphson may stop at a relative accuracy of " + Number(relative),
                  "remove residualTolerance (0, the default, relies on the unit-free step test and "
                  "gives full double precision)"));
    }
  }
  if (s.absolute_tolerance.value > 0.0 &&
      s.absolute_tolerance.value / shortest > 1e3 * kLooseTolerance) {
    out.push_back(
        Warning(line, "settings",
                "absoluteTolerance " + Number(s.absolute_tolerance.value) +
                    " is a length; this model's shortest length is " + Number(shortest) +
                    ", so velocities may be accurate to only " +
                    Number(s.absolute_tolerance.value / shortest) + " relative",
                "remove absoluteTolerance (0, the default: relativeTolerance measures the step "
                "against the mechanism's own sizes)"));
  }
}

// A warning when the assembled configuration lies far from the initial guesses of some point
// or vector: it may be another assembly mode than the one the user drew.
void CheckAssemblyDistance(const System& system, std::span<const double> q, Diagnostics& out) {
  const SystemData& d = system.data();
  const double size = MechanismSize(d);
  std::map<std::string, bool> is_point;
  for (const model::Point& p : d.model.points) is_point[p.name] = true;
  std::map<std::string, double> moved2, length2;
  std::vector<std::string> order;
  for (int c = 0; c < d.dimension; ++c) {
    const Coordinate& co = d.coordinates[c];
    if (co.fixed) continue;
    if (!moved2.count(co.element)) order.push_back(co.element);
    moved2[co.element] += (q[c] - co.initial) * (q[c] - co.initial);
    length2[co.element] += co.initial * co.initial;
  }
  std::string far;
  double farthest = kFarFromGuess, distance = 0.0;
  for (const std::string& element : order) {
    const double scale = is_point[element] ? size : std::max(std::sqrt(length2[element]), 1e-300);
    const double relative = std::sqrt(moved2[element]) / scale;
    if (relative > farthest) {
      farthest = relative;
      far = element;
      distance = std::sqrt(moved2[element]);
    }
  }
  if (far.empty()) return;
  int line = 0;
  for (const auto* list : {&d.model.points, &d.model.vectors}) {
    for (const model::Point& p : *list) {
      if (p.name == far) line = p.where.line;
    }
  }
  const bool point = is_point[far];
  out.push_back(Warning(
      line, far,
      "the configuration assembled at t = 0 lies " + Number(distance) +
          " from the initial guess of " + (point ? "point '" : "vector '") + far + "' (" +
          std::to_string(static_cast<int>(std::lround(100.0 * farthest))) + " % of " +
          (point ? "the mechanism's size" : "its length") + ")",
      "check the assembly mode: give initial guesses (at:) nearer the configuration you mean"));
}

// The unknown coordinates, the constraint equations (drivers excluded) and the number of
// driver equations: what the mobility count compares.
struct Counts {
  std::vector<int> unknowns;     // coordinate indices
  std::vector<int> constraints;  // equation indices
  int drivers = 0;
  int nu() const { return static_cast<int>(unknowns.size()); }
  int nc() const { return static_cast<int>(constraints.size()); }
  bool square() const { return nu() == nc() + drivers; }
};

Counts CountEquations(const SystemData& d) {
  Counts n;
  for (int c = 0; c < d.dimension; ++c) {
    if (!d.coordinates[c].fixed) n.unknowns.push_back(c);
  }
  for (int e = 0; e < static_cast<int>(d.equations.size()); ++e) {
    if (d.equations[e].is_driver) {
      ++n.drivers;
    } else {
      n.constraints.push_back(e);
    }
  }
  return n;
}

// The rank of the constraint Jacobian and the constraints found redundant on the way.
struct Redundancy {
  int rank = 0;
  std::vector<std::string> lines;  // "NAME, line N" of each redundant constraint
  std::string first;               // the first redundant constraint
  int first_line = 0;
};

// Where the rank matters: the assembled configuration when the model assembles (guesses are
// rough, and near a special position they may have any rank), else the guess q.
std::vector<double> RankConfiguration(const model::Model& model, const SystemData& d,
                                      const std::vector<double>& q, bool groups_ok) {
  std::vector<double> at = q;
  if (groups_ok) {
    const System system = System::Compile(model, "");
    Simulation sim(system);
    if (sim.Initialise().ok()) {
      for (int c = 0; c < d.dimension; ++c) at[c] = sim.positions()[c];
    }
  }
  return at;
}

// Jacobian of the constraints (drivers excluded) with respect to the unknowns, at `at`.
Eigen::MatrixXd ConstraintJacobian(const SystemData& d, const Counts& n,
                                   const std::vector<double>& at, const std::vector<Jet>& slots) {
  std::vector<int> column(d.dimension + 1, -1);
  for (int k = 0; k < n.nu(); ++k) column[n.unknowns[k]] = k;
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(n.nc(), n.nu());
  for (int r = 0; r < n.nc(); ++r) {
    for (const RawTerm& t : d.equation_terms[n.constraints[r]]) {
      const double c = t.coef * slots[t.slot].value;
      // A square c (q_a - q_b)^2 has the derivatives 2 c (q_a - q_b) and its negative.
      const double da = t.square ? 2.0 * c * (at[t.a] - at[t.b]) : c * at[t.b];
      const double db = t.square ? -da : c * at[t.a];
      if (column[t.a] >= 0) jac(r, column[t.a]) += da;
      if (column[t.b] >= 0) jac(r, column[t.b]) += db;
    }
  }
  return jac;
}

// The rank of the constraint Jacobian at the rank configuration, with a diagnostic per
// redundant constraint: a warning when the mechanism still runs, else an error.
Redundancy FindRedundantConstraints(const model::Model& model, const SystemData& d, const Counts& n,
                                    const std::vector<double>& q, const std::vector<Jet>& slots,
                                    bool groups_ok, Diagnostics& out) {
  const std::vector<double> at = RankConfiguration(model, d, q, groups_ok);
  const Eigen::MatrixXd jac = ConstraintJacobian(d, n, at, slots);
  // Rows in model order: a row dependent on the rows before it is redundant (Gram-Schmidt,
  // twice for orthogonality).
  std::vector<Eigen::VectorXd> basis;
  std::map<std::string, int> redundant;  // element -> dependent equations
  std::vector<std::string> order;
  for (int r = 0; r < n.nc(); ++r) {
    Eigen::VectorXd row = jac.row(r).transpose();
    const double norm = row.norm();
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& b : basis) row -= b.dot(row) * b;
    }
    const double left = row.norm();
    if (norm == 0.0 || left <= kDependence * norm) {
      const std::string& el = d.equations[n.constraints[r]].element;
      if (redundant[el]++ == 0) order.push_back(el);
      continue;
    }
    basis.push_back(row / left);
  }
  Redundancy result;
  result.rank = static_cast<int>(basis.size());
  // Consistent redundancy (the drivers match the true mobility, and the model assembles) is a
  // warning: the mechanism runs, its groups solved in the least-squares sense. Otherwise the
  // redundant constraints are the first thing to fix.
  const bool runs = groups_ok && n.drivers == n.nu() - result.rank;
  for (const auto& el : order) {
    int line = 0;
    for (const auto& e : d.equations) {
      if (e.element == el) line = e.line;
    }
    if (result.lines.empty()) {
      result.first = el;
      result.first_line = line;
    }
    result.lines.push_back(el + (line > 0 ? ", line " + std::to_string(line) : ""));
    const int k = redundant[el];
    const std::string what = "constraint '" + el + "' is redundant: " +
                             (k == 1 ? std::string("its equation depends")
                                     : std::to_string(k) + " of its equations depend") +
                             " linearly on the constraints before it (at the " +
                             (at == q ? "initial guess" : "assembled configuration") + ")";
    if (runs) {
      out.push_back(Warning(line, el,
                            what + "; the mechanism still has mobility " +
                                std::to_string(n.nu() - result.rank) +
                                ", so its group is solved in the least-squares sense and the "
                                "dependent equations are checked at every step",
                            "nothing to do for a mechanism over-constrained by design; "
                            "removing the constraint saves work"));
    } else {
      out.push_back(Error(line, el, what,
                          "remove it, or replace it by a condition the other constraints do "
                          "not already impose"));
    }
  }
  return result;
}

// An error when the drivers do not match the mobility (unknowns less the Jacobian's rank).
void CheckMobility(const SystemData& d, const Counts& n, const Redundancy& redundancy,
                   Diagnostics& out) {
  const int drivers = n.drivers;
  const int rank = redundancy.rank;
  const int mobility = n.nu() - rank;
  if (drivers == mobility) return;
  // The last driver (one too many, or where more go), else the last constraint.
  int line = 0;
  std::string element;
  for (const auto& e : d.equations) {
    if (e.is_driver || drivers == 0) {
      line = e.line;
      element = e.element;
    }
  }
  const std::string counts =
      "the model has " + Count(drivers, "driver equation") + " but its mobility is " +
      std::to_string(mobility) + " (" + std::to_string(n.nu()) +
      " unknown coordinates, constraint Jacobian of rank " + std::to_string(rank) + ")";
  std::string hint;
  if (!redundancy.lines.empty() && drivers < mobility) {
    // Each redundant row raises the mobility by one: adding drivers would hide the fault.
    line = redundancy.first_line;
    element = redundancy.first;
    std::string names;
    for (const auto& r : redundancy.lines) names += (names.empty() ? "" : "; ") + r;
    hint = "replace the redundant constraint" +
           std::string(redundancy.lines.size() == 1 ? "" : "s") + " first (" + names +
           "): then count the drivers again";
  } else if (drivers > mobility) {
    hint = "remove " + Count(drivers - mobility, "driver equation") + " (" + element +
           (line > 0 ? ", line " + std::to_string(line) : "") +
           "), or free as many constrained coordinates";
  } else {
    hint = "add " + Count(mobility - drivers, "driver equation") + " (one per degree of freedom)";
  }
  out.push_back(Error(line, element, counts, hint));
}

// The error for an assembly at t = 0 that failed with `st`: which group, why, and its equation
// farthest from zero at the last iterate.
Diagnostic AssemblyFailure(const System& system, const Simulation& sim, const StepStatus& st) {
  const SystemData& sd = system.data();
  const GroupInfo& g = sd.groups[st.group];
  std::vector<double> x(sim.positions().begin(), sim.positions().end());
  x.push_back(1.0);
  std::vector<Jet> s0(sd.slots.size());
  sd.EvaluateSlots(0.0, s0.data());
  int worst = g.equations.empty() ? -1 : g.equations[0];
  double worst_value = -1.0;
  for (int e : g.equations) {
    double phi = 0.0;
    for (const RawTerm& t : sd.equation_terms[e]) {
      phi += RawTermValue(t, s0[t.slot].value, x.data());
    }
    if (std::abs(phi) > worst_value) {
      worst_value = std::abs(phi);
      worst = e;
    }
  }
  const int line = g.line > 0 ? g.line : (worst >= 0 ? sd.equations[worst].line : 0);
  std::string worst_text;
  if (worst >= 0) {
    worst_text =
        "; the largest residual is in '" + sd.equations[worst].name + "'" +
        (sd.equations[worst].line > 0 ? " (line " + std::to_string(sd.equations[worst].line) + ")"
                                      : std::string());
  }
  if (st.failure == StepStatus::Failure::kSingularJacobian && st.residual <= 1e-6) {
    return Error(line, g.name,
                 "the Jacobian of group '" + g.name +
                     "' is singular at the assembled configuration (t = 0, residual " +
                     Number(st.residual) + ")",
                 "the group's equations are dependent there: check for redundant "
                 "constraints, or start from a non-singular configuration");
  }
  std::string what;
  switch (st.failure) {
    case StepStatus::Failure::kSingularJacobian:
      what = "its Jacobian became singular after " + std::to_string(st.iterations) + " iterations";
      break;
    case StepStatus::Failure::kNonFinite:
      what = "NaN or Inf after " + std::to_string(st.iterations) + " iterations";
      break;
    case StepStatus::Failure::kInconsistent:
      what = "its redundant equations conflict, they cannot all hold at once (" +
             UnsatisfiedEquations(sd, g, x, s0) + ")";
      break;
    default:
      what = "no convergence after " + std::to_string(st.iterations) + " iterations";
      break;
  }
  const bool conflict = st.failure == StepStatus::Failure::kInconsistent;
  return Error(line, g.name,
               "the initial configuration does not assemble at t = 0: group '" + g.name +
                   "': " + what + ", residual " + Number(st.residual) + worst_text,
               conflict ? "the over-constrained structure cannot assemble: make the "
                          "conflicting constraints agree (lengths, axes), or remove "
                          "the redundant ones"
                        : "move the initial guesses (at:) closer to an assembled "
                          "configuration, or check the lengths and the drivers' values "
                          "at t = 0 (the loop may not close at t = 0)");
}

// Assembly at t = 0 from the initial guesses: an error when it fails, a warning when it lands
// far from the guesses.
void CheckAssembly(const model::Model& model, Diagnostics& out) {
  System system = System::Compile(model, "");
  Simulation sim(system);
  const StepStatus st = sim.Initialise();
  if (st.ok() || st.failure == StepStatus::Failure::kBranchFlip) {
    CheckAssemblyDistance(system, sim.positions(), out);
  } else {
    out.push_back(AssemblyFailure(system, sim, st));
  }
}

}  // namespace

// The numeric check in steps: compile the equations, count unknowns against constraints and
// drivers, find the rank (and the redundant constraints) unless every group is square and
// regular, compare the drivers with the mobility, then the tolerances and the assembly.
Diagnostics CheckNumerics(const model::Model& model) {
  Diagnostics out;
  std::unique_ptr<SystemData> data;
  try {
    data = CompileEquations(model, "");
  } catch (const ModelError& e) {
    out.push_back(Error(e.line(), e.element(), e.what()));
    return out;
  }
  const SystemData& d = *data;
  const Counts n = CountEquations(d);
  const std::vector<double> q = InitialPositions(d);
  std::vector<Jet> slots(d.slots.size());
  d.EvaluateSlots(0.0, slots.data());

  // Groups: compiled here too, so that a square, regular model skips the dense rank analysis.
  bool groups_ok = true;
  try {
    CompileGroups(*data);
  } catch (const ModelError& e) {
    groups_ok = false;
    if (n.square()) {
      out.push_back(Error(e.line(), e.element(), e.what()));
      return out;
    }
  }

  Redundancy redundancy;
  redundancy.rank = n.nc();
  if (!(groups_ok && n.square() && AllGroupJacobiansRegular(d, q, slots))) {
    redundancy = FindRedundantConstraints(model, d, n, q, slots, groups_ok, out);
  }
  CheckMobility(d, n, redundancy, out);
  if (HasErrors(out)) return out;
  if (!groups_ok) {
    try {
      CompileGroups(*data);
    } catch (const ModelError& e) {
      out.push_back(Error(e.line(), e.element(), e.what()));
      return out;
    }
  }

  CheckAbsoluteTolerances(d, out);
  CheckAssembly(model, out);
  return out;
}

}  // namespace gesim::kinematics
