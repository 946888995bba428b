// The numerical part of the coherence check: mobility against the number of drivers (with the
// redundant constraints found from the Jacobian's rank), each group's Jacobian at the initial
// guess, and assembly of the initial configuration at t = 0.
#ifndef GESIM_KINEMATICS_MODEL_CHECK_NUMERIC_H_
#define GESIM_KINEMATICS_MODEL_CHECK_NUMERIC_H_

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::kinematics {

// Runs on a model that passed model::CheckStructure; returns every problem, with its line.
Diagnostics CheckNumerics(const model::Model& model);

}  // namespace gesim::kinematics

#endif  // GESIM_KINEMATICS_MODEL_CHECK_NUMERIC_H_
