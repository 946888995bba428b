"""gesim from Python: kinematic simulation of multibody systems (Group Equations).

Models come from a file (:func:`load`), YAML text (:func:`loads`), a built-in generator
(:func:`new`, the generators of ``gesim new``) or the source paper's synthetic scenario
(:func:`scenario`); they are checked (:meth:`Model.check`), edited element by element with
keyword arguments (:meth:`Model.add_point`, :meth:`Model.add_constraint`, ...), saved
(:meth:`Model.save`) and run (:meth:`Model.run`), which returns the trajectory as NumPy arrays;
:meth:`Model.sweep` runs a design study over its parameters (``gesim sweep``).
The library underneath is the one ``gesim`` and gesim-studio use (docs/python.md).

Example::

    import gesim
    m = gesim.new("four-bar", crank=0.3, t_end=2)
    r = m.run(t_incr=0.01)
    r.t, r.q, r.coordinates, r.outputs["C_y"]
"""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
import threading
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

from . import _gesim
from ._result import Result, SweepResult
from .errors import (ArgumentError, Diagnostic, GesimError, InputError, ModelError,
                     SolveError)

__version__ = _gesim.__version__

__all__ = [
    "load", "loads", "new", "scenario", "mechanisms", "report", "read_trajectory", "Model",
    "Result",
    "SweepResult", "Diagnostic", "GesimError", "ModelError", "SolveError", "ArgumentError",
    "InputError", "__version__",
]

# Settings a run's keyword arguments name directly (the file format's names in `set`).
_SETTING_ARGUMENTS = {"t_end": "tEnd", "t_incr": "tIncr"}


def _checked(raw_model, diagnostics) -> "Model":
    if raw_model is None:
        raise ModelError._from_diagnostics(diagnostics)
    return Model(raw_model, diagnostics)


def load(path: Union[str, os.PathLike]) -> "Model":
    """Reads the model file `path` (YAML, format v1).

    Raises :class:`InputError` when it cannot be read and :class:`ModelError` (with every
    diagnostic of the reader) when it does not read cleanly. The coherence check is
    :meth:`Model.check`.
    """
    return _checked(*_gesim.Model.read_file(os.fspath(path)))


def loads(text: str, file: str = "<text>") -> "Model":
    """Reads a model from YAML text; `file` names it in diagnostics. Raises :class:`ModelError`
    when the text does not read cleanly."""
    if not isinstance(text, str):
        raise ArgumentError(f"text must be a str, not {type(text).__name__}", argument="text")
    return _checked(*_gesim.Model.read_text(text, file))


def mechanisms() -> Dict[str, Dict[str, Any]]:
    """The built-in generators of :func:`new`: name -> {"description", "options": {option:
    (default, description)}}. Option names are ``gesim new``'s with "-" as "_"
    (``base_radius``); "scenario" is :func:`scenario`."""
    out = {}
    for name, description, options in _gesim.mechanisms():
        out[name] = {"description": description,
                     "options": {o.replace("-", "_"): (d, text) for o, d, text in options}}
    return out


def _option_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def new(name: str, **options: Any) -> "Model":
    """A built-in mechanism (``gesim new NAME``) with its options as keyword arguments::

        gesim.new("stewart", drive="legs", height=0.15)
        gesim.new("n-four-bar", n=40, t_end=2)

    Names are the documented option names with "_" for "-" (``base_radius=...``; see
    :func:`mechanisms`); ``gesim.new("scenario", numSG=6, ...)`` is :func:`scenario`. Raises
    :class:`ArgumentError` for an unknown mechanism or option or a bad value, naming it, and
    :class:`ModelError` when the geometry cannot be assembled.
    """
    if name == "scenario":
        return scenario(**options)
    texts = {key.replace("_", "-"): _option_text(value) for key, value in options.items()}
    try:
        return Model(_gesim.make_mechanism(name, texts), [])
    except ArgumentError as e:
        if not e.quantity:
            raise  # an unknown mechanism: nothing to respell
        raise _option_error(name, e, options) from None
    except ModelError as e:
        # A geometry that cannot be assembled: the generator's own text, which may name
        # options ("widen leg-min/leg-max").
        specs = mechanisms().get(name, {}).get("options", {})
        raise ModelError(_python_spelling(str(e), specs), e.diagnostics) from None


def _python_spelling(text: str, specs: Dict[str, Any]) -> str:
    """`text` with each of a generator's options (`specs`, Python names) that the library
    mentions in its spelling ("leg-min", "--leg-min") in Python's ("leg_min"). Whole names only,
    so that "t-end" inside another word, or a mechanism's name, stays."""
    for key in sorted(specs, key=len, reverse=True):
        dashed = key.replace("_", "-")
        if dashed != key:
            text = re.sub(r"(?<![\w-])(?:--)?" + re.escape(dashed) + r"(?![\w-])", key, text)
    return text


def _option_error(name: str, e: ArgumentError, options: Dict[str, Any]) -> ArgumentError:
    """The library's refusal of an option of `gesim.new(name, **options)` in Python's words: the
    option at fault is the library's e.quantity (ArgumentError::argument()), in the spelling the
    caller used."""
    specs = mechanisms().get(name, {}).get("options", {})
    given = next((k for k in options if k.replace("_", "-") == e.quantity),
                 e.quantity.replace("-", "_"))
    if e.reason == "unknown-parameter":
        message = (f"{name}: unknown option {given!r}; the options of {name} are "
                   f"{', '.join(specs)}")
    else:
        # "NAME: bad value 'V' for OPTION (what it is): why" -- what follows the option's
        # description is the rule it broke, which may name other options.
        message = str(e)
        description = specs.get(given, (None, ""))[1]
        head = f" for {e.quantity} ({description}): "
        at = message.rfind(head)
        if at >= 0:
            ours = f" for {given} ({_python_spelling(description, specs)}): "
            message = message[:at] + ours + _python_spelling(message[at + len(head):], specs)
    return ArgumentError(message, e.reason, given, e.quantity)


def scenario(**options: Any) -> "Model":
    """The source paper's synthetic scenario (``gesim new scenario``): a terminal group T and
    numSG structural groups, each running basic routines on generated matrices::

        gesim.scenario(numSG=6, dimT=12, dimSG=15, sparsity=70, nIntIter=1,
                       pattern="random", routines=["solve", "multiply", "add"],
                       tEnd=0.1, tIncr=0.001, seed=1, name="scenario")

    Every argument is optional (the defaults are those above). Raises :class:`ArgumentError`
    naming the argument for a value out of range.
    """
    return Model(_gesim.make_scenario(options), [])


def report(db: Union[str, os.PathLike], table: int = 5, model: str = "",
           all_machines: bool = False, as_dataframe: bool = False):
    """Table 2, 3 or 5 of ``gesim report`` from the results database `db`: a list of rows,
    each a dict column -> cell text; with ``as_dataframe=True`` a pandas DataFrame. `model`
    selects the runs of one model (its name or a hash prefix); only this machine's records
    unless `all_machines`."""
    if table not in (2, 3, 5):
        raise ArgumentError(f"table must be 2, 3 or 5, not {table!r}", argument="table")
    t = _gesim.report(os.fspath(db), int(table), model, all_machines)
    rows = [dict(zip(t["columns"], row)) for row in t["rows"]]
    if as_dataframe:
        import pandas as pd
        return pd.DataFrame(t["rows"], columns=t["columns"])
    return rows


def read_trajectory(path: Union[str, os.PathLike]) -> Result:
    """Reads a trajectory gesim wrote, trajectory.csv or trajectory.h5 (told apart by the
    content, not the name), or the newer of the two in a results folder, as the Result of a run
    gives it: ``columns``, ``table`` (rows x columns), ``t``, ``q``, ``v``, ``a``, ``outputs``
    ... The summary is the HDF5 file's ``summary`` attribute, else the summary.json beside the
    file ({} without one); its list of outputs tells outputs from coordinates. Raises
    InputError naming the file when it is missing, damaged or not a trajectory."""
    raw = _gesim.read_trajectory(os.fspath(path))
    summary: Dict[str, Any] = {}
    text = raw.get("summary_json", "")
    if not text:
        beside = os.path.join(os.path.dirname(raw["path"]), "summary.json")
        if os.path.isfile(beside):
            with open(beside, encoding="utf-8") as f:
                text = f.read()
    if text:
        try:
            summary = json.loads(text)
        except ValueError:
            summary = {}  # a damaged summary costs the outputs' names, not the numbers
    fields = {
        "columns": raw["columns"],
        "data": raw["data"],
        "output_names": list(summary.get("outputs", [])) if isinstance(summary, dict) else [],
        "status": summary.get("status", "") if isinstance(summary, dict) else "",
        "steps_completed": summary.get("steps_completed", 0) if isinstance(summary, dict) else 0,
    }
    return Result(fields, summary if isinstance(summary, dict) else {})


def _threads(value) -> List[Tuple[int, int]]:
    """threads="2x1", (2, 1), or a list of those (the sweeps' choices)."""
    if value is None:
        return []
    if isinstance(value, str) or (isinstance(value, tuple) and len(value) == 2 and
                                  all(isinstance(v, int) for v in value)):
        value = [value]
    out = []
    for item in value:
        if isinstance(item, str):
            parts = item.lower().split("x")
            if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
                raise ArgumentError(f"threads takes \"EXPLICITxIMPLICIT\" (e.g. \"2x1\"), not "
                                    f"{item!r}", argument="threads")
            pair = (int(parts[0]), int(parts[1]))
        elif isinstance(item, (tuple, list)) and len(item) == 2:
            pair = (int(item[0]), int(item[1]))
        else:
            raise ArgumentError(f"threads takes \"2x1\" or (2, 1), not {item!r}",
                                argument="threads")
        if pair[0] < 1 or pair[1] < 1:
            raise ArgumentError(f"threads: both counts must be at least 1, not {item!r}",
                                argument="threads")
        out.append(pair)
    return out


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number_text(value, argument: str, name: str) -> str:
    # repr: the shortest text that reads back as the same double, so that the library's parse
    # gives the values `gesim sweep --vary` would for the same digits.
    if not _is_number(value) or not math.isfinite(value):
        raise ArgumentError(f"{argument}[{name!r}]: {value!r} is not a finite number",
                            argument=argument)
    return repr(value) if isinstance(value, float) else str(int(value))


def _check_count(value, argument: str, least: int) -> None:
    if not isinstance(value, int) or isinstance(value, bool) or value < least:
        raise ArgumentError(f"{argument} must be an integer >= {least}, not {value!r}",
                            argument=argument)


def _named_ranges(value, argument: str, empty_ok: bool = False, sizes=(2, 3)):
    """The (name, tuple) items of a dict argument of Model.sweep (vary, limits)."""
    if not isinstance(value, dict) or (not value and not empty_ok):
        raise ArgumentError(f"{argument} must be a non-empty dict name -> range, e.g. "
                            f"{{\"L1\": (0.5, 1.5, 11)}}, not {value!r}", argument=argument)
    items = []
    for name, item in value.items():
        if not isinstance(name, str) or not name or "=" in name:
            raise ArgumentError(f"{argument}: {name!r} is not a name", argument=argument)
        if not isinstance(item, (tuple, list)) or len(item) not in sizes:
            shape = "(min, max)" if sizes == (2,) else "(from, to, count) or (from, to)"
            raise ArgumentError(f"{argument}[{name!r}] takes {shape}, not {item!r}",
                                argument=argument)
        items.append((name, tuple(item)))
    return items


def _variation_text(name: str, value: Tuple, design: str) -> str:
    """vary's (from, to[, count]) as gesim sweep's NAME=FROM:TO[:COUNT], which the library
    parses and checks."""
    text = f"{name}={_number_text(value[0], 'vary', name)}:{_number_text(value[1], 'vary', name)}"
    if len(value) == 3:
        count = value[2]
        if not isinstance(count, int) or isinstance(count, bool):
            raise ArgumentError(f"vary[{name!r}]: the count must be an integer, not {count!r}",
                                argument="vary")
        text += f":{count}"
    elif design == "grid":
        raise ArgumentError(f"vary[{name!r}]: a grid needs a count (from, to, count), or use "
                            f"design=\"lhs\"", argument="vary")
    return text


def _backends(value) -> List[str]:
    # None: the model's config, else auto; "auto" names auto, which wins over the config as
    # `gesim run --backend auto` does.
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    return [str(v) for v in value]


def _yaml_item(fields: Dict[str, Any]) -> str:
    # JSON is YAML: the element's flow map, read with the file format's rules.
    return json.dumps({k: v for k, v in fields.items() if v is not None})


class Model:
    """A gesim model: check it, edit it, save it, run it.

    Get one from :func:`load`, :func:`loads`, :func:`new` or :func:`scenario`; an empty planar
    or spatial model is ``gesim.loads("gesim: 1\\ndimension: 2\\n")``.
    """

    _KINDS = ("parameter", "point", "vector", "constraint", "driver", "group", "connection",
              "output")

    def __init__(self, raw: "_gesim.Model", diagnostics: Optional[List[Diagnostic]] = None):
        self._m = raw
        self.read_diagnostics: List[Diagnostic] = list(diagnostics or [])

    # -- reading and writing ------------------------------------------------------------
    @property
    def name(self) -> str:
        """The model's name ("" when it has none)."""
        return self._m.name

    @property
    def file(self) -> str:
        """The file the model was read from or saved to, as diagnostics name it."""
        return self._m.file

    @property
    def dimension(self) -> int:
        """2 (planar) or 3 (spatial)."""
        return self._m.dimension

    @property
    def synthetic(self) -> bool:
        """True for a synthetic scenario."""
        return self._m.synthetic

    @property
    def parameters(self) -> Dict[str, float]:
        """The parameters and their values."""
        return self._m.parameters

    def names(self, kind: str) -> List[str]:
        """The names of one kind of element ("point", "constraint", ..., "connection"), in the
        file's order."""
        if kind not in self._KINDS:
            raise ArgumentError(f"kind must be one of {', '.join(self._KINDS)}, not {kind!r}",
                                argument="kind")
        return self._m.names(kind)

    def to_yaml(self) -> str:
        """The model as YAML text (format v1), as :meth:`save` writes it."""
        return self._m.to_yaml()

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Writes the model to `path` atomically (a failed save leaves the old file); later
        diagnostics name `path`. Raises :class:`InputError`."""
        self._m.save(os.fspath(path))

    def copy(self) -> "Model":
        """An independent copy (edits to one do not change the other)."""
        return Model(self._m.copy(), self.read_diagnostics)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Model) and self._m.same_as(other._m)

    def __repr__(self) -> str:
        kind = "scenario" if self.synthetic else f"{self.dimension}D mechanism"
        return f"<gesim.Model {self.name or self.file!r}: {kind}>"

    # -- checking -----------------------------------------------------------------------
    def check(self, set: Optional[Dict[str, Any]] = None, numeric: bool = True
              ) -> List[Diagnostic]:
        """The coherence check of ``gesim check``: every diagnostic (reader, structure, and
        numerics when `numeric` and the structure is clean), errors and warnings. `set` gives
        parameter values and settings (file-format names: tEnd, tIncr, ...) as a run would.
        An empty list, or only warnings, means the model can run. Never raises for the
        model's problems; :meth:`raise_if_incoherent` does."""
        return list(self._m.check(dict(set or {}), numeric))

    def raise_if_incoherent(self, set: Optional[Dict[str, Any]] = None) -> List[Diagnostic]:
        """:meth:`check`, raising :class:`ModelError` (carrying the diagnostics) on an error;
        returns the warnings otherwise."""
        diagnostics = self.check(set)
        if any(d.is_error for d in diagnostics):
            raise ModelError._from_diagnostics(diagnostics)
        return diagnostics

    # -- running ------------------------------------------------------------------------
    def run(self, t_end: Optional[float] = None, t_incr: Optional[float] = None,
            set: Optional[Dict[str, Any]] = None, backend: Union[str, Sequence[str], None] = None,
            threads: Union[str, Tuple[int, int], Sequence[Any], None] = None,
            on_failure: Optional[str] = None,
            progress: Optional[Callable[[int, int, Optional[float]], Any]] = None,
            mode: Optional[str] = None, db: Union[str, os.PathLike, None] = None,
            out: Union[str, os.PathLike, None] = None, repetitions: Optional[int] = None,
            passes: Optional[int] = None, gpus: Optional[int] = None,
            allow_oversubscription: bool = False, allow_foreign: bool = False,
            allow_large: bool = False) -> Union[Result, SweepResult]:
        """Checks and runs the model as ``gesim run`` does.

        * `t_end`, `t_incr`: the time settings (else the model's); `set`: parameter values and
          settings by their file-format names (``{"L1": 0.3, "maxIterations": 50}``).
        * `backend`: the linear-algebra backend ("dense-small", "sparse-klu", a per-group
          choice "terminal=dense-small,structural=sparse-klu", or a list of such entries);
          "auto": each group's fastest, calibrated on its own Jacobian (over the config's);
          None: the model's config, else "auto". `threads`: "2x1" or (2, 1)
          (explicit x implicit; a list of them for the sweeps). `gpus`: GPUs to use.
        * `on_failure`: "stop" (a failed step raises :class:`SolveError`) or "continue" (the
          failures are in ``Result.failures``); else the model's onFailure.
        * `progress(step, steps, time)`: called after every step with the GIL held (`time` is
          None between a sweep's runs); an exception it raises cancels the run and propagates.
        * `mode`: "simple" (the default unless the model's config says otherwise), "normal",
          "training" or "autotuning"; `db`: the results database (a simple run is stored only
          when `db` is given; the other modes default to gesim.db beside the model file);
          `repetitions`, `passes`: the sweeps' counts.
        * `out`: write a simple run's trajectory.csv and summary.json in this folder, as
          ``gesim run --out`` does (else no file is written: the results stay in memory).

        Returns a :class:`Result` (simple mode) or a :class:`SweepResult`. Raises
        :class:`ModelError` (incoherent model), :class:`SolveError` (a failed step stopped
        the run), :class:`ArgumentError` (a bad argument, named), :class:`InputError`, and
        KeyboardInterrupt on Ctrl-C (the run stops between steps and stores nothing).
        The GIL is released while the engine runs, so runs in several threads overlap.
        """
        values = dict(set or {})
        for argument, key in _SETTING_ARGUMENTS.items():
            value = locals()[argument]
            if value is not None:
                values[key] = value
        if on_failure is not None and on_failure not in ("stop", "continue"):
            raise ArgumentError(f"on_failure must be \"stop\" or \"continue\", not "
                                f"{on_failure!r}", argument="on_failure")
        if progress is not None and not callable(progress):
            raise ArgumentError("progress must be callable (step, steps, time)",
                                argument="progress")
        for name, value in (("repetitions", repetitions), ("passes", passes), ("gpus", gpus)):
            if value is not None and (not isinstance(value, int) or isinstance(value, bool) or
                                      value < (0 if name == "gpus" else 1)):
                raise ArgumentError(f"{name} must be an integer >= "
                                    f"{0 if name == 'gpus' else 1}, not {value!r}",
                                    argument=name)
        out_dir = os.fspath(out) if out is not None else ""
        raw = self._m.run(
            values, mode, _threads(threads), _backends(backend), gpus, out_dir, out is not None,
            os.fspath(db) if db is not None else "", db is not None, repetitions, passes,
            None if on_failure is None else on_failure == "stop", progress,
            threading.current_thread() is threading.main_thread(), allow_oversubscription,
            allow_foreign, allow_large)
        if not raw["coherent"]:
            raise ModelError._from_diagnostics(raw["diagnostics"])
        if raw["mode"] != "simple":
            return SweepResult(raw)
        summary = json.loads(raw["summary_json"]) if raw.get("summary_json") else {}
        result = Result(raw, summary)
        if raw["cancelled"]:
            raise KeyboardInterrupt("the run was cancelled")
        if not raw["ok"]:
            stop = raw["failure_list"][-1] if raw["failure_list"] else {}
            raise SolveError(raw.get("failure") or "the run stopped", group=stop.get("group", ""),
                             time=stop.get("time", math.nan), step=stop.get("step", 0),
                             residual=stop.get("residual", math.nan), kind=stop.get("kind", ""),
                             result=result)
        return result

    def sweep(self, vary: Dict[str, Sequence[float]], design: str = "grid",
              samples: Optional[int] = None, seed: Optional[int] = None, threads: int = 1,
              out: Union[str, os.PathLike, None] = None,
              backend: Union[str, Sequence[str], None] = None,
              limits: Optional[Dict[str, Sequence[float]]] = None, trajectories: bool = False,
              progress: Optional[Callable[[int, int, None], Any]] = None,
              as_dataframe: bool = False):
        """A design study, as ``gesim sweep`` runs it (docs/design-studies.md): every variant of
        this mechanism model over a design of experiments of its parameters and numeric
        settings, each checked, compiled and run in simple mode (no database).

        * `vary`: quantity -> (from, to, count), a parameter or a numeric setting by its
          file-format name (tEnd, tIncr, absoluteTolerance, relativeTolerance,
          residualTolerance, maxIterations): ``{"L1": (0.5, 1.5, 11)}``; with
          ``design="lhs"`` (from, to) (a count is ignored).
        * `design`: "grid" (every combination of the values, the last quantity varying
          fastest) or "lhs" (a Latin hypercube of `samples` points drawn with `seed`, 1 when
          None: the same seed gives the same points on every machine).
        * `limits`: output -> (min, max), a range the output must stay in (a variant that
          leaves it fails with kind "limit" at the first time it does).
        * `backend`: every variant's backend ("dense-small", "sparse-klu", a per-group choice or
          a list of such entries); None: the model's config backend, else dense-small (never
          auto, so that the table is the same in every study).
        * `threads`: variants run at once, one per thread; the table is the same whatever it is.
        * `out`: write the table to OUT/study.csv and OUT/study.json (an earlier study's there,
          and OUT/variants, are removed first), with each variant's summary.json and
          trajectory.csv in OUT/variants/K when `trajectories`; else nothing is written.
        * `progress(done, total, None)`: called on this thread, with the GIL held, as variants
          end; an exception it raises cancels the study and propagates.

        Returns the table, one row per variant in the design's order, each a dict of study.csv's
        columns: variant, the varied quantities, status ("assembled" or "failed"), group, time,
        step, kind, reason (the first failure; "" or None when assembled), max_residual and
        OUTPUT:min, OUTPUT:max, OUTPUT:final for each output (None where the CSV is empty);
        with ``as_dataframe=True`` a pandas DataFrame of those columns. A failed variant is a
        row, not an exception. Raises :class:`ModelError` (incoherent base model),
        :class:`ArgumentError` (a bad argument, named), :class:`InputError` (`out` cannot be
        written), and KeyboardInterrupt on Ctrl-C (the study stops between steps and writes no
        table). The GIL is released while the variants run.
        """
        if design not in ("grid", "lhs"):
            raise ArgumentError(f"design must be \"grid\" or \"lhs\", not {design!r}",
                                argument="design")
        variations = [_variation_text(name, value, design) for name, value in
                      _named_ranges(vary, "vary")]
        limit_texts = [f"{name}={_number_text(value[0], 'limits', name)}:"
                       f"{_number_text(value[1], 'limits', name)}"
                       for name, value in _named_ranges(limits or {}, "limits", empty_ok=True,
                                                        sizes=(2,))]
        if design == "lhs":
            if samples is None:
                raise ArgumentError("design=\"lhs\" needs samples=N", argument="samples")
            _check_count(samples, "samples", 1)
            if seed is not None:
                _check_count(seed, "seed", 0)
        elif samples is not None or seed is not None:
            raise ArgumentError("samples and seed are for design=\"lhs\"",
                                argument="samples" if samples is not None else "seed")
        _check_count(threads, "threads", 1)
        if progress is not None and not callable(progress):
            raise ArgumentError("progress must be callable (done, total, None)",
                                argument="progress")
        if trajectories and out is None:
            raise ArgumentError("trajectories=True needs out= (the folder they go to)",
                                argument="trajectories")
        on_main = threading.current_thread() is threading.main_thread()
        arguments = (variations, limit_texts, design, samples or 0,
                     1 if seed is None else seed, _backends(backend), threads)
        if out is not None:
            raw = self._m.sweep(*arguments, os.fspath(out), bool(trajectories), progress,
                                on_main)
        else:
            # The variants' working folders need a place: a temporary one, removed after.
            with tempfile.TemporaryDirectory(prefix="gesim-sweep-") as work:
                raw = self._m.sweep(*arguments, work, False, progress, on_main)
        if not raw["coherent"]:
            raise ModelError._from_diagnostics(raw["diagnostics"])
        if raw["cancelled"]:
            raise KeyboardInterrupt("the study was cancelled; no table was written")
        if as_dataframe:
            import pandas as pd
            return pd.DataFrame(raw["rows"], columns=raw["columns"])
        return [dict(zip(raw["columns"], row)) for row in raw["rows"]]

    # -- editing ------------------------------------------------------------------------
    def _add(self, section: str, fields: Dict[str, Any], group: str = "") -> str:
        if not isinstance(fields.get("name", ""), str):
            raise ArgumentError("name must be a str", argument="name")
        return self._m.add_element(section, _yaml_item(fields), group or "")

    def add_parameter(self, name: str, value: Union[float, str]) -> str:
        """Adds parameter `name` with `value` (a number or an expression of other parameters,
        e.g. "2*L1"). Returns the edit's summary ("add parameter L1"). Refusals raise
        :class:`ArgumentError` (a used name) or :class:`ModelError` (the file format's
        message for a bad value)."""
        return self._add("parameters", {"name": name, "value": value})

    def set_parameter(self, name: str, value: Union[float, str]) -> None:
        """Changes parameter `name`'s value (a number or an expression)."""
        self._m.set_parameter(name, json.dumps(value))

    def add_point(self, name: str, at: Optional[Sequence[Any]] = None,
                  fixed: Optional[Sequence[Any]] = None, group: str = "") -> str:
        """Adds a point: unknown, starting `at` (its coordinates solved for; in `group` when
        the model has groups), or `fixed` (a constant). Coordinates are numbers or expressions,
        as many as the model's dimension::

            m.add_point("B", at=[0, 1])
            m.add_point("A", fixed=[0, 0])
        """
        if (at is None) == (fixed is None):
            raise ArgumentError("add_point takes one of at= (an unknown point) or fixed= "
                                "(a constant)", argument="at")
        return self._add("points", {"name": name, "at": _list(at), "fixed": _list(fixed)}, group)

    def add_unit_vector(self, name: str, at: Optional[Sequence[Any]] = None,
                        fixed: Optional[Sequence[Any]] = None, group: str = "") -> str:
        """Adds a unit vector, unknown (`at`: its starting direction) or `fixed`."""
        if (at is None) == (fixed is None):
            raise ArgumentError("add_unit_vector takes one of at= or fixed=", argument="at")
        return self._add("vectors", {"name": name, "at": _list(at), "fixed": _list(fixed)},
                         group)

    add_vector = add_unit_vector

    def add_constraint(self, name: str, kind: str, group: str = "", **fields: Any) -> str:
        """Adds a constraint of `kind` with the file format's keys as keyword arguments::

            m.add_constraint("AB", kind="distance", points=["A", "B"], length="L1")

        (docs/model-format.md lists the kinds and their keys.)"""
        return self._add("constraints", {"name": name, "kind": kind, **fields}, group)

    def add_driver(self, name: str, kind: str, law: Union[str, Dict[str, Any], None] = None,
                   group: str = "", **fields: Any) -> str:
        """Adds a driver (a prescribed motion) of `kind` with its motion `law`, a dict of the
        file's law keys or a law type with its keys in `fields` prefixed ``law_``::

            m.add_driver("crank_drive", kind="angle", a="ex", b=["A", "B"],
                         law={"type": "linear", "value": 0, "rate": 6.283})
            m.add_driver("d", kind="angle", a="ex", b=["A", "B"], law="harmonic",
                         law_amplitude=1.0, law_frequency=1.0)
        """
        law_fields = {k[4:]: fields.pop(k) for k in list(fields) if k.startswith("law_")}
        if isinstance(law, str):
            law = {"type": law, **law_fields}
        elif law_fields:
            raise ArgumentError("law_* arguments need law= as the law's type", argument="law")
        return self._add("drivers", {"name": name, "kind": kind, **fields, "law": law}, group)

    def add_group(self, name: str, unknowns: Sequence[str] = (), equations: Sequence[str] = (),
                  after: Iterable[str] = (), **fields: Any) -> str:
        """Adds a group owning `unknowns` (points, vectors) and `equations` (constraints,
        drivers); `after` lists the groups it depends on (connections from them). A scenario's
        group takes ``size=`` and ``sparsity=`` instead."""
        item = {"name": name, **fields}
        if unknowns or not self.synthetic:
            item["unknowns"] = list(unknowns)
        if equations or not self.synthetic:
            item["equations"] = list(equations)
        summary = self._add("groups", item)
        for source in after:
            self.add_connection(source, name)
        return summary

    def add_connection(self, source: str, target: str) -> str:
        """Adds the connection `source` -> `target` (target is solved after source)."""
        return self._add("connections", {"from": source, "to": target})

    def add_output(self, name: str, kind: str, **fields: Any) -> str:
        """Adds an output (a quantity written with the trajectory) of `kind` (distance,
        coordinate, angle) with the file's keys: ``m.add_output("C_y", kind="coordinate",
        point="C", axis="y")``."""
        return self._add("outputs", {"name": name, "kind": kind, **fields})

    def _kind_of(self, name: str, kind: Optional[str]) -> str:
        if kind is not None:
            if kind not in self._KINDS:
                raise ArgumentError(f"kind must be one of {', '.join(self._KINDS)}, not "
                                    f"{kind!r}", argument="kind")
            return kind
        found = [k for k in self._KINDS if name in self._m.names(k)]
        if not found:
            raise ArgumentError(f"the model has no element named {name!r}", argument="name")
        if len(found) > 1:
            raise ArgumentError(f"{name!r} names a {' and a '.join(found)}: say which with "
                                f"kind=", argument="kind")
        return found[0]

    def remove(self, name: str, kind: Optional[str] = None) -> str:
        """Removes element `name` (its `kind` when the name is used by several kinds; a
        connection is named "FROM -> TO"). Refused, naming them, when equations use it."""
        return self._m.remove(self._kind_of(name, kind), name)

    def rename(self, name: str, new_name: str, kind: Optional[str] = None) -> str:
        """Renames element `name` to `new_name` with every reference to it."""
        return self._m.rename(self._kind_of(name, kind), name, new_name)

    def users_of(self, name: str, kind: Optional[str] = None) -> List[str]:
        """The elements whose equations use `name` ("constraint AB", ...)."""
        return self._m.users_of(self._kind_of(name, kind), name)


def _list(value):
    return None if value is None else list(value)
