gesim: 1
name: scenario
description: "The source paper's synthetic scenario: a terminal group T (dimT 12) then 6 structural groups SG1..SG6 (dimSG 15) after it, 70% zeros, random patterns; write groups and connections for any other DAG. Made by: gesim new scenario --numSG 6 --dimT 12 --dimSG 15 --sparsity 70 --nIntIter 1 --pattern random --tEnd 0.1 --tIncr 0.001 --seed 1"
scenario: {numSG: 6, dimT: 12, dimSG: 15, sparsity: 70, nIntIter: 1, pattern: random, routines: [solve, multiply, add], seed: 1}
settings: {tEnd: 0.1, tIncr: 0.001, absoluteTolerance: 0, relativeTolerance: 1e-13, residualTolerance: 0, maxIterations: 25, onFailure: stop, trajectory: coordinates}
scripts: {maxThreads: 0, threads: ["1x1", "2x1", "1x2"], gpus: [0], backends: [dense-small, dense-lapack, sparse-klu]}
config: {mode: simple, repetitions: 2, explicitThreads: 1, implicitThreads: 1, backend: dense-small, gpus: 0, gpuInterface: device}
