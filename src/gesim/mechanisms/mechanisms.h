// The built-in mechanisms: generators of mechanism models (`gesim new NAME --PARAM VALUE`).
// Geometry, coordinates and DAG of each: docs/mechanisms.md.
#ifndef GESIM_MECHANISMS_MECHANISMS_H_
#define GESIM_MECHANISMS_MECHANISMS_H_

#include <map>
#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::mechanisms {

struct ParameterSpec {
  std::string name;           // as on the command line, without "--" (e.g. "base-radius")
  std::string default_value;  // as text ("1.0", "pose")
  std::string description;    // one line, with the unit
};

struct MechanismInfo {
  std::string name;  // "stewart", "four-bar", "n-four-bar", "slider-crank", "truck"
  std::string description;
  std::vector<ParameterSpec> parameters;
};

// Every built-in mechanism, in a stable order.
const std::vector<MechanismInfo>& BuiltInMechanisms();

// Builds the model of mechanism `name` with `parameters` (name -> value text) overriding the
// defaults. Throws ArgumentError for an unknown mechanism, an unknown parameter or a bad value
// (naming it and listing what is allowed), and ModelError when the geometry cannot be assembled
// (e.g. a Stewart leg leaving its limits during the prescribed motion).
model::Model MakeMechanism(const std::string& name,
                           const std::map<std::string, std::string>& parameters = {});

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_MECHANISMS_H_
