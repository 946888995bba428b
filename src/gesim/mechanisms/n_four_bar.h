// A chain of N planar four-bar loops (parallelograms) driven by one crank: groups
// crank -> loop1 -> ... -> loopN, a DAG of depth N + 1 and width 1. See docs/mechanisms.md.
#ifndef GESIM_MECHANISMS_N_FOUR_BAR_H_
#define GESIM_MECHANISMS_N_FOUR_BAR_H_

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/model/model.h"

namespace gesim::mechanisms {

MechanismInfo NFourBarInfo();
model::Model MakeNFourBar(const Parameters& parameters);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_N_FOUR_BAR_H_
