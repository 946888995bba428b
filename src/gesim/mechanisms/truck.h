// A truck's rigid-axle suspensions hanging from a chassis whose pose is prescribed: terminal
// group "chassis" and N independent axle groups (a star DAG of width N). See docs/mechanisms.md.
#ifndef GESIM_MECHANISMS_TRUCK_H_
#define GESIM_MECHANISMS_TRUCK_H_

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/model/model.h"

namespace gesim::mechanisms {

MechanismInfo TruckInfo();
model::Model MakeTruck(const Parameters& parameters);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_TRUCK_H_
