// The slider-crank: a driven crank A-B, a rod B-C and a slider C on a line; planar, or spatial
// (crank about a tilted axis, slider line out of the crank plane). Groups crank -> rod.
#ifndef GESIM_MECHANISMS_SLIDER_CRANK_H_
#define GESIM_MECHANISMS_SLIDER_CRANK_H_

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/model/model.h"

namespace gesim::mechanisms {

MechanismInfo SliderCrankInfo();
model::Model MakeSliderCrank(const Parameters& parameters);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_SLIDER_CRANK_H_
