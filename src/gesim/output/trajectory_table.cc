#include "gesim/output/trajectory_table.h"

namespace gesim::output {

int TrajectoryTable::Find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace gesim::output
