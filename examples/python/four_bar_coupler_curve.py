"""The coupler curve of a four-bar: the path of a point fixed on the coupler BC over one crank
turn, from the trajectory's NumPy arrays; plotted with matplotlib when it is installed.

    python3 four_bar_coupler_curve.py [OUT_DIR]
"""

import os
import sys

import numpy as np

import gesim


def coupler_curve(crank=0.3, offset=0.5, lift=0.3):
    """Points B + offset*(C - B) + lift*perp(C - B) over one turn (the crank turns at 1 Hz)."""
    m = gesim.new("four-bar", crank=crank, t_end=1.0, t_incr=0.005)
    r = m.run()
    col = {name: i for i, name in enumerate(r.coordinates)}
    b = r.q[:, [col["B.x"], col["B.y"]]]
    c = r.q[:, [col["C.x"], col["C.y"]]]
    bc = c - b
    perp = np.stack([-bc[:, 1], bc[:, 0]], axis=1)
    return r.t, b + offset * bc + lift * perp


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    t, p = coupler_curve()
    closed = np.linalg.norm(p[-1] - p[0])
    print(f"coupler curve: {len(t)} points, x in [{p[:, 0].min():.4f}, {p[:, 0].max():.4f}], "
          f"y in [{p[:, 1].min():.4f}, {p[:, 1].max():.4f}], closes within {closed:.2e} m")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (apt-get install python3-matplotlib)")
        return
    fig, ax = plt.subplots()
    ax.plot(p[:, 0], p[:, 1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("four-bar coupler curve")
    path = os.path.join(out, "coupler_curve.png")
    fig.savefig(path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
