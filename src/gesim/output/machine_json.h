// The machine a measurement was taken on, as the one JSON object that summary.json and the
// benchmark outputs share, so that results from different machines never mix.
#ifndef GESIM_OUTPUT_MACHINE_JSON_H_
#define GESIM_OUTPUT_MACHINE_JSON_H_

#include <nlohmann/json.hpp>

#include "gesim/core/machine.h"

namespace gesim::output {

inline nlohmann::ordered_json MachineJson(const MachineInfo& machine = ThisMachine()) {
  return {{"cpu", machine.cpu_model},
          {"logical_cores", machine.logical_cores},
          {"os", machine.os},
          {"compiler", machine.compiler},
          {"hostname", machine.hostname}};
}

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_MACHINE_JSON_H_
