"""The Result of a simple run: the trajectory as NumPy arrays, the outputs and the summary."""

from __future__ import annotations

from typing import Any, Dict, List

import numpy as np


class Result:
    """What a simple run of a mechanism computed.

    ``t`` (steps+1,), ``q``, ``v`` and ``a`` (steps+1 x coordinates) are the time, the unknown
    coordinates and their first and second time derivatives, row 0 the initial configuration;
    ``coordinates`` names the columns of q, v and a ("B.x", ...). ``outputs`` maps each output's
    name to its values over time (``output_rates`` and ``output_accelerations`` to its
    derivatives). ``table`` and ``columns`` are trajectory.csv's numbers and header. ``summary``
    is summary.json's content. ``status`` is "ok" or "failures" (``on_failure="continue"``);
    ``failures`` lists the failed steps (dicts with step, time, group, kind, residual, message).
    A synthetic scenario has no trajectory: its arrays are empty and ``summary`` says all.
    """

    def __init__(self, raw: Dict[str, Any], summary: Dict[str, Any]):
        self.columns: List[str] = list(raw.get("columns", []))
        table = raw.get("data")
        self.table: np.ndarray = table if table is not None else np.zeros((0, 0))
        self.summary: Dict[str, Any] = summary
        self.status: str = raw.get("status", "")
        self.failures: List[Dict[str, Any]] = list(raw.get("failure_list", []))
        self.steps: int = int(raw.get("steps_completed", 0))
        self.configuration: str = raw.get("configuration", "")
        self.wall_seconds: float = float(raw.get("wall_seconds", 0.0))
        self.stored: bool = bool(raw.get("stored", False))
        self.database: str = raw.get("database", "")
        output_names = set(raw.get("output_names", []))
        names = self.columns
        q = [i for i, n in enumerate(names) if n.startswith("q:")]
        v = [i for i, n in enumerate(names) if n.startswith("v:")]
        a = [i for i, n in enumerate(names) if n.startswith("a:")]
        q_names = [names[i][2:] for i in q]
        coords = [k for k, n in enumerate(q_names) if n not in output_names]
        outs = [k for k, n in enumerate(q_names) if n in output_names]
        self.coordinates: List[str] = [q_names[k] for k in coords]
        tab = self.table
        rows = tab.shape[0]
        self.t: np.ndarray = tab[:, 0] if tab.shape[1] > 0 else np.zeros(rows)

        def block(indices, which):
            return tab[:, [indices[k] for k in which]] if which else np.zeros((rows, 0))

        self.q: np.ndarray = block(q, coords)
        self.v: np.ndarray = block(v, coords)
        self.a: np.ndarray = block(a, coords)
        self.outputs: Dict[str, np.ndarray] = {q_names[k]: tab[:, q[k]] for k in outs}
        self.output_rates: Dict[str, np.ndarray] = {q_names[k]: tab[:, v[k]] for k in outs}
        self.output_accelerations: Dict[str, np.ndarray] = {q_names[k]: tab[:, a[k]]
                                                             for k in outs}

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        return (f"<gesim.Result {self.status}: {len(self)} rows, {len(self.coordinates)} "
                f"coordinates, {len(self.outputs)} outputs>")

    def to_pandas(self):
        """The trajectory as a pandas DataFrame indexed by t, with trajectory.csv's columns
        ("q:B.x", "v:B.x", ...). Needs pandas (ImportError naming it otherwise)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Result.to_pandas() needs pandas (apt-get install python3-pandas)"
                              ) from e
        frame = pd.DataFrame(self.table[:, 1:], columns=self.columns[1:], index=self.t)
        frame.index.name = "t"
        return frame


class SweepResult:
    """What the normal, training or autotuning mode did (their dicts as attributes).

    ``mode`` names it; ``database`` is where the runs or samples are stored. Normal mode:
    ``runs`` (every run of the sweep: configuration, wall_seconds, ok ...), ``best``,
    ``planned``, ``ran``, ``skipped``, ``failed``. Training: ``planned``, ``ran``, ``samples``,
    ``notes``. Autotuning: ``chosen`` (the configuration's key), ``predicted_seconds``,
    ``wall_seconds``, ``predictions``, ``record``.
    """

    def __init__(self, raw: Dict[str, Any]):
        self._raw = dict(raw)
        for key, value in raw.items():
            if key not in ("diagnostics", "coherent", "columns", "data"):
                setattr(self, key, value)

    def as_dict(self) -> Dict[str, Any]:
        """Everything the mode returned, as a dict."""
        return {k: v for k, v in self._raw.items() if k not in ("columns", "data")}

    def __repr__(self) -> str:
        return f"<gesim.SweepResult {self._raw.get('mode')}: ok={self._raw.get('ok')}>"
