// The structural part of the coherence check: names, references, numbers, groups, the DAG.
// The numerical part (mobility, redundant constraints, assembly at t = 0) needs the solver and
// lives in kinematics/model_check_numeric.h; `gesim check` runs both.
#ifndef GESIM_MODEL_MODEL_CHECK_H_
#define GESIM_MODEL_MODEL_CHECK_H_

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::model {

// Every problem found, in file order: unknown references, duplicate names, non-finite or
// out-of-range numbers, a point or equation in no group or in two, a non-square group, a cycle
// in the DAG, a group whose equations use unknowns of a group that is not its ancestor.
Diagnostics CheckStructure(const Model& model);

}  // namespace gesim::model

#endif  // GESIM_MODEL_MODEL_CHECK_H_
