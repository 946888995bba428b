#include "gesim/mechanisms/crank.h"

#include <numbers>

#include "gesim/mechanisms/builder.h"

namespace gesim::mechanisms {

std::vector<ParameterSpec> CrankParameterSpecs() {
  return {
      {"crank-law", "linear", "crank motion: linear (constant speed) or harmonic (oscillating)"},
      {"crank-angle", "0", "crank angle at t = 0, from the x axis (deg)"},
      {"crank-speed", "1", "crank speed of the linear law (rev/s)"},
      {"crank-amplitude", "60", "amplitude of the harmonic law (deg)"},
      {"crank-frequency", "1", "frequency of the harmonic law (Hz)"},
  };
}

model::MotionLaw CrankLaw(const Parameters& p) {
  constexpr double kPi = std::numbers::pi;
  // Every parameter is parsed, used or not, so a bad value never passes silently.
  const double angle = p.Number("crank-angle") * kPi / 180.0;
  const double speed = p.Number("crank-speed");
  const double amplitude = p.Number("crank-amplitude") * kPi / 180.0;
  const double frequency = p.Positive("crank-frequency");
  if (p.Choice("crank-law", {"linear", "harmonic"}) == "linear") {
    return LinearLaw(angle, 2.0 * kPi * speed);
  }
  return HarmonicLaw(angle, amplitude, 2.0 * kPi * frequency, 0.0);
}

}  // namespace gesim::mechanisms
