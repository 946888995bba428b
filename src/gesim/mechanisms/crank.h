// The driven crank shared by the four-bar and the slider-crank: its parameters and its motion
// law (constant speed by default, or harmonic oscillation).
#ifndef GESIM_MECHANISMS_CRANK_H_
#define GESIM_MECHANISMS_CRANK_H_

#include <vector>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/model/model.h"

namespace gesim::mechanisms {

// crank-law, crank-angle, crank-speed, crank-amplitude, crank-frequency.
std::vector<ParameterSpec> CrankParameterSpecs();

// linear:   phi(t) = crank-angle + 2 pi crank-speed t
// harmonic: phi(t) = crank-angle + crank-amplitude sin(2 pi crank-frequency t)
// (angles in radians in the law; degrees on the command line).
model::MotionLaw CrankLaw(const Parameters& parameters);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_CRANK_H_
