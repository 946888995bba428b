// Small models built in code for the output module's tests.
#ifndef GESIM_OUTPUT_TESTING_MODELS_H_
#define GESIM_OUTPUT_TESTING_MODELS_H_

#include "gesim/model/model.h"

namespace gesim::output::testing {

// Planar: A fixed at the origin, B unknown on the unit circle |B - A| = 1, its x driven by
// x(t) = x0 + rate t; so y = sqrt(1 - x^2). Outputs: "radius" (|B - A|) and "height" (B.y).
// With x0 + rate * t_end > 1 the circle runs out and the steps past x = 1 fail.
inline model::Model SlidingCircle(double x0 = 0.6, double rate = 0.1, double t_end = 0.1,
                                  double t_incr = 0.01) {
  model::Model m;
  m.name = "sliding-circle";
  m.dimension = 2;
  model::Point a;
  a.name = "A";
  a.at = {0.0, 0.0};
  a.fixed = true;
  model::Point b;
  b.name = "B";
  b.at = {x0, 0.9};  // a rough guess above the x axis
  m.points = {a, b};
  model::Constraint radius;
  radius.name = "on_circle";
  radius.kind = model::Constraint::Kind::kDistance;
  radius.points = {"A", "B"};
  radius.length = 1.0;
  m.constraints = {radius};
  model::Driver drive;
  drive.name = "drive_x";
  drive.kind = model::Driver::Kind::kCoordinate;
  drive.point = "B";
  drive.axis = 0;
  drive.law.type = model::MotionLaw::Type::kLinear;
  drive.law.value = x0;
  drive.law.rate = rate;
  m.drivers = {drive};
  model::Output r;
  r.name = "radius";
  r.kind = model::Output::Kind::kDistance;
  r.points = {"A", "B"};
  model::Output h;
  h.name = "height";
  h.kind = model::Output::Kind::kCoordinate;
  h.point = "B";
  h.axis = 1;
  m.outputs = {r, h};
  m.settings.t_end = t_end;
  m.settings.t_incr = t_incr;
  return m;
}

}  // namespace gesim::output::testing

#endif  // GESIM_OUTPUT_TESTING_MODELS_H_
