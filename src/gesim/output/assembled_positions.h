// The assembled configuration of a mechanism at t = 0: its points and vectors after the
// kinematics module's assembly from the initial guesses (kinematics::Simulation::Initialise),
// as a view draws it after the coherence check.
#ifndef GESIM_OUTPUT_ASSEMBLED_POSITIONS_H_
#define GESIM_OUTPUT_ASSEMBLED_POSITIONS_H_

#include <optional>
#include <string>

#include "gesim/model/mechanism_positions.h"
#include "gesim/model/model.h"

namespace gesim::output {

// The positions at t = 0 after assembly. nullopt, with `error` saying why (the model does not
// compile, or the assembly fails: the group, time and residual), when there is none.
std::optional<model::MechanismPositions> AssembledPositions(const model::Model& model,
                                                            std::string* error);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_ASSEMBLED_POSITIONS_H_
