"""A Stewart platform's workspace over heave and roll: for each pair of amplitudes, does the
prescribed motion keep every leg within its limits, and what is the longest leg? A motion that
leaves the limits is refused when the model is made (gesim.ModelError), a step that does not
converge raises gesim.SolveError.

    python3 stewart_workspace.py [N]     (an N x N grid; default 4)
"""

import sys

import numpy as np

import gesim


def scan(heaves, rolls):
    rows = []
    for heave in heaves:
        row = []
        for roll in rolls:
            try:
                m = gesim.new("stewart", heave=heave, roll=roll, surge=0, sway=0, pitch=0, yaw=0,
                              t_end=1.0, t_incr=0.02)
                r = m.run()
            except (gesim.ModelError, gesim.SolveError):
                row.append(None)
                continue
            legs = [v for name, v in r.outputs.items() if name.endswith("_length")]
            row.append(float(np.max(legs)) if legs else float("nan"))
        rows.append(row)
    return rows


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    heaves = np.linspace(0.0, 0.6, n)
    rolls = np.linspace(0.0, 40.0, n)
    grid = scan(heaves, rolls)
    print("longest leg (m) by heave (rows, m) and roll (columns, deg); - : out of reach")
    print("heave\\roll " + " ".join(f"{r:7.1f}" for r in rolls))
    for heave, row in zip(heaves, grid):
        cells = " ".join("      -" if v is None else f"{v:7.3f}" for v in row)
        print(f"{heave:10.3f} {cells}")
    reachable = sum(v is not None for row in grid for v in row)
    print(f"reachable: {reachable} of {n * n}")


if __name__ == "__main__":
    main()
