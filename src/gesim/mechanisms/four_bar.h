// The planar four-bar linkage: a driven crank A-B, a coupler B-C and a rocker D-C, in two groups
// (crank -> dyad). Geometry and equations: docs/mechanisms.md.
#ifndef GESIM_MECHANISMS_FOUR_BAR_H_
#define GESIM_MECHANISMS_FOUR_BAR_H_

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/model/model.h"

namespace gesim::mechanisms {

MechanismInfo FourBarInfo();
model::Model MakeFourBar(const Parameters& parameters);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_FOUR_BAR_H_
