"""An autotuning session on the source paper's synthetic scenario: train the cost model on this
machine, let the autotuner choose a configuration, measure every configuration in normal mode,
and compare (the paper's Table 5).

    python3 autotuning_session.py [DB]      (default: autotuning.db in the current folder)
"""

import sys

import gesim


def main():
    db = sys.argv[1] if len(sys.argv) > 1 else "autotuning.db"
    m = gesim.scenario(numSG=3, dimT=12, dimSG=10, sparsity=70, tEnd=0.01)
    choices = dict(threads=["1x1"], backend=["dense-small", "sparse-klu"])
    training = m.run(mode="training", db=db, repetitions=1, **choices)
    print(f"training: {training.samples} samples stored in {db}")
    tuned = m.run(mode="autotuning", db=db, **choices)
    print(f"autotuning chose {tuned.chosen} (predicted {tuned.predicted_seconds:.3g} s, "
          f"measured {tuned.wall_seconds:.3g} s)")
    normal = m.run(mode="normal", db=db, repetitions=2, **choices)
    print(f"normal mode: {normal.ran} runs; best {normal.best['configuration']} "
          f"{normal.best['wall_seconds']:.3g} s")
    for row in gesim.report(db, table=5):
        print("table 5:", ", ".join(f"{k}={v}" for k, v in row.items()))


if __name__ == "__main__":
    main()
