"""A Stewart platform's workspace as a design study (Model.sweep, the study of `gesim sweep`):
the heave and roll amplitudes of its prescribed motion become parameters, a grid of them runs
over two threads, and a variant whose legs leave 0.8..1.5 m fails with kind "limit"
(docs/design-studies.md does the same from the command line).

    python3 stewart_design_study.py [N] [OUT]   (an N x N grid, default 5; OUT: write the
                                                 study's study.csv and study.json there)
"""

import re
import sys

import gesim


def stewart_with_amplitudes():
    """gesim.new("stewart") with its heave and roll amplitudes as parameters heave_amp (m) and
    roll_amp (deg), the edit docs/design-studies.md makes with sed."""
    text = gesim.new("stewart", t_incr=0.005).to_yaml()
    text = text.replace("dimension: 3\n", "dimension: 3\nparameters:\n"
                        "  - {name: heave_amp, value: 0.05}\n"
                        "  - {name: roll_amp, value: 5}\n", 1)
    lines = []
    for line in text.splitlines(keepends=True):
        if "name: heave," in line:
            line = re.sub(r"amplitude: [0-9.e-]*", "amplitude: heave_amp", line)
        if "name: attitude," in line:
            line = re.sub(r"roll: \{type: harmonic, offset: 0, amplitude: [0-9.e-]*",
                          'roll: {type: harmonic, offset: 0, amplitude: "roll_amp*deg"', line)
        lines.append(line)
    return gesim.loads("".join(lines), file="stewart.yaml")


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    out = sys.argv[2] if len(sys.argv) > 2 else None
    m = stewart_with_amplitudes()
    legs = {f"leg{i}_length": (0.8, 1.5) for i in range(1, 7)}
    rows = m.sweep(vary={"heave_amp": (0.0, 0.4, n), "roll_amp": (0.0, 30.0, n)},
                   limits=legs, threads=2, out=out)
    rolls = sorted({row["roll_amp"] for row in rows})
    print("longest leg 3 (m) by heave (rows, m) and roll (columns, deg); - : a leg leaves "
          "0.8..1.5 m")
    print("heave\\roll " + " ".join(f"{r:7.1f}" for r in rolls))
    for i in range(0, len(rows), n):
        line = rows[i:i + n]
        cells = " ".join("      -" if row["status"] == "failed" else
                         f"{row['leg3_length:max']:7.3f}" for row in line)
        print(f"{line[0]['heave_amp']:10.3f} {cells}")
    failed = [row for row in rows if row["status"] == "failed"]
    print(f"assembled: {len(rows) - len(failed)} of {len(rows)}")
    if failed:
        first = failed[0]
        print(f"first failure: variant {first['variant']} (heave_amp={first['heave_amp']:g} "
              f"roll_amp={first['roll_amp']:g}): {first['kind']} at t = {first['time']:g}: "
              f"{first['reason']}")


if __name__ == "__main__":
    main()
