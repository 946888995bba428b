// The structural check: the order of its parts, and the checks of the document itself, its
// parameters and its settings. The mechanism's elements are checked in model_check_mechanism.cc,
// its groups in model_check_groups.cc, a synthetic model's scenario and the run sections in
// model_check_run_sections.cc.
#include "gesim/model/model_check.h"

#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gesim/model/model_check_internal.h"
#include "gesim/model/model_check_run_sections.h"
#include "gesim/model/utf8.h"

namespace gesim::model {

namespace internal {

namespace {

constexpr double kMaxSteps = 1e8;

}  // namespace

Diagnostics Checker::Run() {
  CheckModel();
  CheckText();
  CheckParameters();
  CheckPoints();
  for (const Constraint& c : m_.constraints) CheckConstraint(c);
  for (const Driver& d : m_.drivers) CheckDriver(d);
  CheckEquationNames();
  CheckOutputs();
  CheckSettings();
  if (m_.is_synthetic()) {
    CheckScenario(m_, *this);
    CheckNoMechanism(m_, *this);
  }
  if (m_.groups.empty()) {
    if (m_.is_synthetic() && m_.auto_groups) {
      Add(m_.auto_groups_where, "",
          "'groups: auto' decomposes a mechanism's equations; a synthetic scenario has none",
          "leave groups out for the scenario's DAG (T followed by SG1..SGn), or list the "
          "groups");
    }
    ReportDagProblems();
    if (!m_.is_synthetic()) CheckGlobal();
  } else {
    ReportDagProblems();
    if (m_.is_synthetic()) {
      CheckSyntheticGroups(m_, *this);
    } else {
      CheckGroups();
    }
    if (!m_.is_synthetic()) CheckAncestors();
  }
  CheckScripts(m_, *this);
  CheckConfig(m_, *this);
  return Finish();
}

bool Checker::Finite(const Scalar& s, const Location& where, const std::string& element,
                     const std::string& what) {
  if (std::isfinite(s.value)) return true;
  std::string written = s.text.empty() ? "" : " ('" + s.text + "')";
  Add(At(s, where), element, what + " is not a finite number" + written,
      "write a finite number; check for a division by zero or sqrt/log/acos of a value out of "
      "range");
  return false;
}

void Checker::FiniteAll(const std::vector<Scalar>& values, const Location& where,
                        const std::string& element, const std::string& what) {
  for (const Scalar& s : values) {
    if (!Finite(s, where, element, what)) return;
  }
}

void Checker::CheckModel() {
  if (m_.format_version != kFormatVersion) {
    Add({}, "", "unsupported format version " + std::to_string(m_.format_version),
        "write 'gesim: " + std::to_string(kFormatVersion) + "'");
  }
  if (!DimensionOk()) {
    Add(m_.dimension_where, "", "dimension must be 2 or 3, not " + std::to_string(m_.dimension),
        "write dimension: 2 for a planar model or dimension: 3 for a spatial one");
  }
}

void Checker::CheckText() {
  auto check = [&](const std::string& text, const Location& where, const std::string& what) {
    const std::size_t bad = FirstInvalidUtf8(text);
    if (bad == text.size()) return;
    std::string shown;  // the text with each bad byte as \\xHH, so the message is UTF-8
    for (std::string_view rest = text; !rest.empty();) {
      const std::size_t good = FirstInvalidUtf8(rest);
      shown += rest.substr(0, good);
      if (good == rest.size()) break;
      static const char* const kHex = "0123456789ABCDEF";
      const auto c = static_cast<unsigned char>(rest[good]);
      shown += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
      rest.remove_prefix(good + 1);
    }
    Add(where, "", what + " '" + shown + "' is not UTF-8 text",
        "write it in UTF-8 (results are JSON, which is UTF-8 only)");
  };
  check(m_.name, {}, "the model's name");
  check(m_.description, {}, "the model's description");
  for (const Parameter& p : m_.parameters) check(p.name, p.where, "the parameter name");
  for (const Point& p : m_.points) check(p.name, p.where, "the point name");
  for (const Vector& v : m_.vectors) check(v.name, v.where, "the vector name");
  for (const Constraint& c : m_.constraints) check(c.name, c.where, "the constraint name");
  for (const Driver& d : m_.drivers) check(d.name, d.where, "the driver name");
  for (const Group& g : m_.groups) check(g.name, g.where, "the group name");
  for (const Output& o : m_.outputs) check(o.name, o.where, "the output name");
}

void Checker::CheckParameters() {
  std::map<std::string, const Parameter*> seen;
  for (const Parameter& p : m_.parameters) {
    if (p.name.empty()) {
      Add(p.where, "", "a parameter has no name", "write {name: L1, value: 1.0}");
      continue;
    }
    if (auto [it, inserted] = seen.emplace(p.name, &p); !inserted) {
      Add(p.where, p.name,
          "duplicate parameter name (first defined at line " +
              std::to_string(it->second->where.line) + ")",
          "rename one of the parameters");
    }
    Finite(p.value, p.where, p.name, "the value");
  }
}

void Checker::CheckSettings() {
  const Settings& s = m_.settings;
  auto positive = [&](const Scalar& v, const std::string& key, const std::string& hint) {
    if (!Finite(v, s.where, "settings", key)) return false;
    if (v.value <= 0.0) {
      Add(At(v, s.where), "settings", key + " must be positive, not " + Number(v.value), hint);
      return false;
    }
    return true;
  };
  const bool t_end = positive(s.t_end, "tEnd", "give the duration of the run in seconds");
  const bool t_incr = positive(s.t_incr, "tIncr", "give the time step in seconds");
  if (t_end && t_incr && s.t_incr.value > s.t_end.value) {
    Add(At(s.t_incr, s.where), "settings",
        "tIncr = " + Number(s.t_incr.value) + " is larger than tEnd = " + Number(s.t_end.value) +
            ": the one step would end past tEnd",
        "make tIncr at most tEnd (tIncr is the time step, tEnd the duration of the run)");
  }
  if (t_end && t_incr && s.t_end.value / s.t_incr.value > kMaxSteps) {
    Add(At(s.t_incr, s.where), "settings",
        "tEnd / tIncr = " + Number(s.t_end.value / s.t_incr.value) +
            " steps is more than the limit of 1e8",
        "increase tIncr or shorten tEnd");
  }
  // Each tolerance may be 0 (that test never stops Newton-Raphson on its own), but not all:
  // then only an exact zero would converge.
  auto non_negative = [&](const Scalar& v, const std::string& key, const std::string& hint) {
    if (!Finite(v, s.where, "settings", key)) return false;
    if (v.value < 0.0) {
      Add(At(v, s.where), "settings", key + " must be 0 or positive, not " + Number(v.value), hint);
      return false;
    }
    return true;
  };
  const bool abs_ok = non_negative(s.absolute_tolerance, "absoluteTolerance",
                                   "give 0 (the default: the step test is relative), or a "
                                   "length in the model's unit");
  const bool rel_ok = non_negative(s.relative_tolerance, "relativeTolerance",
                                   "give a small tolerance relative to the mechanism's size "
                                   "(the default is 1e-13)");
  const bool res_ok =
      non_negative(s.residual_tolerance, "residualTolerance",
                   "give 0 (the default: only the unit-free step test), or a bound on ||Phi||");
  if (abs_ok && rel_ok && res_ok && s.residual_tolerance.value == 0.0 &&
      s.absolute_tolerance.value + s.relative_tolerance.value == 0.0) {
    Add(At(s.residual_tolerance, s.where), "settings",
        "residualTolerance, absoluteTolerance and relativeTolerance are all 0, so Newton-Raphson "
        "could only stop on an exact solution",
        "give relativeTolerance > 0 (the unit-free step test; 1e-13 is the default)");
  }
  if (s.max_iterations < 1) {
    Add(s.where, "settings",
        "maxIterations must be at least 1, not " + std::to_string(s.max_iterations),
        "give the Newton-Raphson iteration limit per group and step (25)");
  }
}

}  // namespace internal

Diagnostics CheckStructure(const Model& model) { return internal::Checker(model).Run(); }

}  // namespace gesim::model
