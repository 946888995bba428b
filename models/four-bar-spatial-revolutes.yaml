gesim: 1
name: four-bar-spatial-revolutes
description: "the planar four-bar of four-bar.yaml written as a spatial mechanism: three moving bodies, each with its own points and its own axis vector, joined by spatial revolute joints. Grübler's count gives it no mobility (7 of its 27 constraint equations are redundant), yet it moves with one degree of freedom: gesim finds the rank, warns about the redundant constraints and solves the group in the least-squares sense"
dimension: 3
parameters:
  - {name: L1, value: 0.3}
  - {name: L2, value: 1}
  - {name: L3, value: 0.8}
  - {name: L4, value: 0.9}
points:
  - {name: A, fixed: [0, 0, 0]}
  - {name: D, fixed: [L4, 0, 0]}
  - {name: B1, at: [L1, 0, 0]}
  - {name: B2, at: [L1, 0, 0]}
  - {name: C2, at: [0.9, 0.8, 0]}
  - {name: C3, at: [0.9, 0.8, 0]}
vectors:
  - {name: ez, fixed: [0, 0, 1]}
  - {name: ex, fixed: [1, 0, 0]}
  - {name: u1, at: [0, 0, 1]}
  - {name: u2, at: [0, 0, 1]}
  - {name: u3, at: [0, 0, 1]}
constraints:
  # crank A-B1 about its axis u1
  - {name: crank_length, kind: distance, points: [A, B1], length: L1}
  - {name: crank_normal, kind: dot, a: [A, B1], b: u1, value: 0}
  - {name: crank_axis_unit, kind: unit, vector: u1}
  # coupler B2-C2 about u2
  - {name: coupler_length, kind: distance, points: [B2, C2], length: L2}
  - {name: coupler_normal, kind: dot, a: [B2, C2], b: u2, value: 0}
  - {name: coupler_axis_unit, kind: unit, vector: u2}
  # rocker D-C3 about u3
  - {name: rocker_length, kind: distance, points: [D, C3], length: L3}
  - {name: rocker_normal, kind: dot, a: [D, C3], b: u3, value: 0}
  - {name: rocker_axis_unit, kind: unit, vector: u3}
  # the four spatial revolute joints
  - {name: joint_A, kind: linear, target: u1, terms: [[1, ez]]}
  - {name: joint_B, kind: revolute, points: [B1, B2], vectors: [u1, u2]}
  - {name: joint_C, kind: revolute, points: [C2, C3], vectors: [u2, u3]}
  - {name: joint_D, kind: linear, target: u3, terms: [[1, ez]]}
drivers:
  - {name: phi, kind: angle, a: ex, b: [A, B1], axis: ez, law: {type: linear, value: 0, rate: 6.283185307179586}}
outputs:
  - {name: rocker_angle, kind: angle, a: ex, b: [D, C3]}
  - {name: Cz, kind: coordinate, point: C3, axis: z}
settings: {tEnd: 1, tIncr: 0.001, absoluteTolerance: 0, relativeTolerance: 1e-13, residualTolerance: 0, maxIterations: 25, onFailure: stop, trajectory: coordinates}
