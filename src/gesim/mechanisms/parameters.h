// The command-line parameters of one built-in mechanism: the declared specs with the user's
// overrides, parsed and range-checked on request. Every error is an ArgumentError that names the
// mechanism, the parameter and what is allowed; its argument() is that parameter, as declared (a
// bad value) or as given (an unknown name).
#ifndef GESIM_MECHANISMS_PARAMETERS_H_
#define GESIM_MECHANISMS_PARAMETERS_H_

#include <map>
#include <string>
#include <vector>

#include "gesim/mechanisms/mechanisms.h"

namespace gesim::mechanisms {

class Parameters {
 public:
  // Throws ArgumentError when `overrides` names a parameter `info` does not declare.
  Parameters(const MechanismInfo& info, const std::map<std::string, std::string>& overrides);

  // The value text (override or default) of a declared parameter.
  const std::string& Text(const std::string& name) const;

  // A finite number.
  double Number(const std::string& name) const;
  // A finite number > 0.
  double Positive(const std::string& name) const;
  // A finite number >= 0.
  double NonNegative(const std::string& name) const;
  // A finite number in [low, high].
  double InRange(const std::string& name, double low, double high) const;
  // An integer in [low, high].
  int Integer(const std::string& name, int low, int high) const;
  // One of `choices`.
  const std::string& Choice(const std::string& name, const std::vector<std::string>& choices) const;
  // true or false.
  bool Bool(const std::string& name) const;

  // An ArgumentError naming the mechanism and the parameter:
  // "four-bar: bad value 'x' for coupler (...): <what>".
  [[noreturn]] void Fail(const std::string& name, const std::string& what) const;

  // "gesim new NAME --p1 v1 --p2 v2 ..." with every parameter (defaults included), in spec order:
  // the command line that regenerates this model.
  std::string CommandLine() const;

  // The two time settings every mechanism has (t-end, t-incr): positive, t-incr <= t-end.
  double TEnd() const;
  double TIncr() const;

 private:
  MechanismInfo info_;
  std::map<std::string, std::string> values_;
};

// The specs of the settings every mechanism declares last: t-end and t-incr.
std::vector<ParameterSpec> TimeParameterSpecs();

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_PARAMETERS_H_
