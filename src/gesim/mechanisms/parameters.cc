#include "gesim/mechanisms/parameters.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/text.h"

namespace gesim::mechanisms {

namespace {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The whole text must be a number; from_chars rejects leading '+' and spaces, which is fine for
// a command line.
bool ParseDouble(const std::string& text, double* out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, *out);
  return ec == std::errc() && ptr == end && begin != end;
}

}  // namespace

Parameters::Parameters(const MechanismInfo& info,
                       const std::map<std::string, std::string>& overrides)
    : info_(info) {
  for (const ParameterSpec& spec : info_.parameters) values_[spec.name] = spec.default_value;
  for (const auto& [name, value] : overrides) {
    if (values_.count(name) == 0) {
      std::vector<std::string> allowed;
      for (const ParameterSpec& spec : info_.parameters) allowed.push_back(spec.name);
      throw ArgumentError(info_.name + ": unknown parameter '" + name + "'; the parameters of " +
                              info_.name + " are " + Join(allowed, ", "),
                          "unknown-parameter", name);
    }
    values_[name] = value;
  }
}

const std::string& Parameters::Text(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    // A generator asking for a parameter it did not declare is a bug of the generator.
    throw std::logic_error(info_.name + ": undeclared parameter '" + name + "'");
  }
  return it->second;
}

void Parameters::Fail(const std::string& name, const std::string& what) const {
  std::string unit;
  for (const ParameterSpec& spec : info_.parameters) {
    if (spec.name == name) unit = " (" + spec.description + ")";
  }
  throw ArgumentError(
      info_.name + ": bad value '" + Text(name) + "' for " + name + unit + ": " + what,
      "bad-parameter-value", name);
}

double Parameters::Number(const std::string& name) const {
  double v = 0.0;
  if (!ParseDouble(Text(name), &v)) Fail(name, "expected a number");
  if (!std::isfinite(v)) Fail(name, "expected a finite number");
  return v;
}

double Parameters::Positive(const std::string& name) const {
  double v = Number(name);
  if (!(v > 0.0)) Fail(name, "must be > 0");
  return v;
}

double Parameters::NonNegative(const std::string& name) const {
  double v = Number(name);
  if (v < 0.0) Fail(name, "must be >= 0");
  return v;
}

double Parameters::InRange(const std::string& name, double low, double high) const {
  double v = Number(name);
  if (v < low || v > high) {
    Fail(name, "must lie in [" + FormatNumber(low) + ", " + FormatNumber(high) + "]");
  }
  return v;
}

int Parameters::Integer(const std::string& name, int low, int high) const {
  const std::string& text = Text(name);
  long long v = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || begin == end) Fail(name, "expected an integer");
  if (v < low || v > high) {
    Fail(name, "must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return static_cast<int>(v);
}

const std::string& Parameters::Choice(const std::string& name,
                                      const std::vector<std::string>& choices) const {
  const std::string& text = Text(name);
  if (std::find(choices.begin(), choices.end(), text) == choices.end()) {
    Fail(name, "expected one of " + Join(choices, ", "));
  }
  return text;
}

bool Parameters::Bool(const std::string& name) const {
  return Choice(name, {"false", "true"}) == "true";
}

std::string Parameters::CommandLine() const {
  std::string out = "gesim new " + info_.name;
  for (const ParameterSpec& spec : info_.parameters)
    out += " --" + spec.name + " " + Text(spec.name);
  return out;
}

double Parameters::TEnd() const { return Positive("t-end"); }

double Parameters::TIncr() const {
  double incr = Positive("t-incr");
  if (incr > TEnd()) Fail("t-incr", "must not exceed t-end " + Text("t-end"));
  // The solver runs round(tEnd / tIncr) steps; cap it so a typo does not ask for 1e12 steps.
  if (TEnd() / incr > 1e8) Fail("t-incr", "gives more than 1e8 steps for t-end " + Text("t-end"));
  return incr;
}

std::vector<ParameterSpec> TimeParameterSpecs() {
  return {{"t-end", "1", "end time of the run (s)"}, {"t-incr", "0.001", "time step (s)"}};
}

}  // namespace gesim::mechanisms
