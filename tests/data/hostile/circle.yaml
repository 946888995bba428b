# The model the hostile reproducers vary: coherent, 20 steps.
gesim: 1
name: circle
description: a point on a circle
dimension: 2
parameters:
  - {name: x0, value: 0.6}
  - {name: rate, value: 0.1}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [x0, 0.9]}
constraints:
  - {name: on_circle, kind: distance, points: [A, B], length: 1}
drivers:
  - {name: drive_x, kind: coordinate, point: B, axis: x, law: {type: linear, value: x0, rate: rate}}
groups:
  - {name: g, unknowns: [B], equations: [on_circle, drive_x]}
outputs:
  - {name: height, kind: coordinate, point: B, axis: y}
settings: {tEnd: 0.2, tIncr: 0.01}
