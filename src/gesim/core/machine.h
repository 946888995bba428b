// What machine a run happened on: recorded beside every timing so results never mix.
#ifndef GESIM_CORE_MACHINE_H_
#define GESIM_CORE_MACHINE_H_

#include <string>

namespace gesim {

struct MachineInfo {
  std::string cpu_model;  // from /proc/cpuinfo
  int logical_cores = 0;  // std::thread::hardware_concurrency
  std::string os;         // uname sysname + release
  std::string compiler;   // compiler that built gesim
  std::string hostname;
};

// Reads the machine's description once; cheap after the first call.
const MachineInfo& ThisMachine();

}  // namespace gesim

#endif  // GESIM_CORE_MACHINE_H_
