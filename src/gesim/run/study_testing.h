// Test fixtures of the run module's design studies: a model whose assembly boundary has a closed
// form. Tests only (not installed).
#ifndef GESIM_RUN_STUDY_TESTING_H_
#define GESIM_RUN_STUDY_TESTING_H_

namespace gesim::run::fixture {

// A centred slider-crank (offset 0): crank r = 0.1 turning at one revolution per second, rod l.
// It turns all the way round only when l > r; for l < r the rod cannot reach the slider's line
// once r sin(wt) > l, first at t* = asin(l / r) / (2 pi). Assembled, the piston x = r cos +
// sqrt(l^2 - r^2 sin^2) spans [l - r, l + r] (at t = 0.5 and t = 0) and ends at l + r (t = 1).
inline constexpr const char* kCentredSliderCrank = R"(gesim: 1
name: centred-slider-crank
dimension: 2
parameters:
  - {name: r, value: 0.1}
  - {name: l, value: 0.35}
points:
  - {name: A, fixed: [0, 0]}
  - {name: O, fixed: [0, 0]}
  - {name: B, at: [r, 0]}
  - {name: C, at: ["r + l", 0]}
vectors:
  - {name: ex, fixed: [1, 0]}
  - {name: ey, fixed: [0, 1]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: r}
  - {name: rod, kind: distance, points: [B, C], length: l}
  - {name: slider, kind: dot, a: ey, b: [O, C], value: 0}
drivers:
  - {name: crank_angle, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: "2*pi"}}
groups:
  - {name: crank, unknowns: [B], equations: [crank, crank_angle]}
  - {name: rod, unknowns: [C], equations: [rod, slider]}
connections:
  - {from: crank, to: rod}
outputs:
  - {name: piston, kind: coordinate, point: C, axis: x}
settings: {tEnd: 1, tIncr: 0.005}
)";

}  // namespace gesim::run::fixture

#endif  // GESIM_RUN_STUDY_TESTING_H_
