# A planar four-bar written by hand without groups: gesim decomposes it automatically into the
# finest DAG of square groups, B (crank) then C (dyad), the split models/four-bar.yaml writes by
# hand; 'gesim check' lists them and 'gesim decompose' writes them out.
gesim: 1
name: four-bar-global
dimension: 2
parameters:
  - {name: crank, value: 0.3}
  - {name: coupler, value: 1.0}
  - {name: rocker, value: 0.8}
  - {name: ground, value: 0.9}
points:
  - {name: A, fixed: [0, 0]}
  - {name: D, fixed: [ground, 0]}
  - {name: B, at: [crank, 0]}
  - {name: C, at: [0.9, 0.8]}
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank_length, kind: distance, points: [A, B], length: crank}
  - {name: coupler_length, kind: distance, points: [B, C], length: coupler}
  - {name: rocker_length, kind: distance, points: [D, C], length: rocker}
drivers:
  - {name: crank_drive, kind: angle, a: ex, b: [A, B],
     law: {type: table, t: [0, 0.25, 0.5, 0.75, 1], values: [0, 0.8, 1.6, 0.8, 0]}}
outputs:
  - {name: rocker_angle, kind: angle, a: ex, b: [D, C]}
settings: {tEnd: 1, tIncr: 0.002}
