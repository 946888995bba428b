# A planar offset slider-crank written by hand: the crank A-B turns at one revolution per
# second, the rod B-C drives the slider C along the line y = e.
gesim: 1
name: slider-crank-by-hand
description: offset slider-crank with named parameters, two groups (crank -> rod)
dimension: 2
parameters:
  - {name: r, value: 0.1}            # crank length (m)
  - {name: l, value: 0.35}           # rod length (m)
  - {name: e, value: 0.02}           # slider offset (m)
  - {name: omega, value: "2*pi"}     # crank speed (rad/s)
points:
  - {name: A, fixed: [0, 0]}
  - {name: O, fixed: [0, e]}
  - {name: B, at: [r, 0]}
  - {name: C, at: ["r + sqrt(l^2 - e^2)", e]}
vectors:
  - {name: ex, fixed: [1, 0]}
  - {name: ey, fixed: [0, 1]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: r}
  - {name: rod, kind: distance, points: [B, C], length: l}
  - {name: slider, kind: dot, a: ey, b: [O, C], value: 0}
drivers:
  - {name: crank_angle, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: omega}}
groups:
  - {name: crank, unknowns: [B], equations: [crank, crank_angle]}
  - {name: rod, unknowns: [C], equations: [rod, slider]}
connections:
  - {from: crank, to: rod}
outputs:
  - {name: piston, kind: coordinate, point: C, axis: x}
settings: {tEnd: 2, tIncr: 0.001}
