// The Stewart platform: a platform (terminal group, 12 natural coordinates) on six legs
// (universal joint at the base, cylinder + piston, spherical joint at the platform; 15
// coordinates each). Geometry, coordinates and equations: docs/mechanisms.md.
#ifndef GESIM_MECHANISMS_STEWART_H_
#define GESIM_MECHANISMS_STEWART_H_

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/model/model.h"

namespace gesim::mechanisms {

MechanismInfo StewartInfo();
model::Model MakeStewart(const Parameters& parameters);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_STEWART_H_
