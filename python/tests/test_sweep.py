"""Design studies from Python (Model.sweep) against `gesim sweep`: the same table, byte for byte;
failed variants as rows; bad arguments named; Ctrl-C and the progress function cancel."""

import csv
import io
import math
import os
import signal
import threading
import time

import pytest

import gesim

# A centred slider-crank, crank r = 0.1 turning once a second, rod l (the run module's fixture,
# src/gesim/run/study_testing.h): it assembles over the whole turn only when l > r; for l < r
# the rod cannot reach the slider's line once r sin(2 pi t) > l, first at
# t* = asin(l / r) / (2 pi). Assembled, the piston spans [l - r, l + r] and ends at l + r.
SLIDER_CRANK = """gesim: 1
name: centred-slider-crank
dimension: 2
parameters:
  - {name: r, value: 0.1}
  - {name: l, value: 0.35}
points:
  - {name: A, fixed: [0, 0]}
  - {name: O, fixed: [0, 0]}
  - {name: B, at: [r, 0]}
  - {name: C, at: ["r + l", 0]}
vectors:
  - {name: ex, fixed: [1, 0]}
  - {name: ey, fixed: [0, 1]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: r}
  - {name: rod, kind: distance, points: [B, C], length: l}
  - {name: slider, kind: dot, a: ey, b: [O, C], value: 0}
drivers:
  - {name: crank_angle, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: "2*pi"}}
groups:
  - {name: crank, unknowns: [B], equations: [crank, crank_angle]}
  - {name: rod, unknowns: [C], equations: [rod, slider]}
connections:
  - {from: crank, to: rod}
outputs:
  - {name: piston, kind: coordinate, point: C, axis: x}
settings: {tEnd: 1, tIncr: 0.005}
"""

R = 0.1
STEP = 0.005


@pytest.fixture
def model_file(tmp_path):
    path = tmp_path / "slider-crank.yaml"
    path.write_text(SLIDER_CRANK)
    return path


def test_the_table_is_the_one_gesim_sweep_writes(model_file, tmp_path, cli):
    cli("sweep", model_file, "--vary", "l=0.05:0.25:3", "--vary", "tIncr=0.005:0.01:2",
        "--out", tmp_path / "cli")
    m = gesim.load(model_file)
    rows = m.sweep(vary={"l": (0.05, 0.25, 3), "tIncr": (0.005, 0.01, 2)}, out=tmp_path / "py")
    ours = (tmp_path / "py" / "study.csv").read_bytes()
    assert ours == (tmp_path / "cli" / "study.csv").read_bytes()
    assert (tmp_path / "py" / "study.json").is_file()
    # The rows returned are the CSV's: same columns, same values (None where it is empty).
    parsed = list(csv.reader(io.StringIO(ours.decode())))
    assert list(rows[0]) == parsed[0]
    assert len(rows) == len(parsed) - 1 == 6
    for row, line in zip(rows, parsed[1:]):
        for column, text in zip(parsed[0], line):
            value = row[column]
            if text == "":
                assert value in (None, ""), (column, value)
            elif isinstance(value, str):
                assert value == text, column
            else:
                assert float(text) == value, (column, text, value)
    # No out=: the same table, and no file anywhere.
    assert m.sweep(vary={"l": (0.05, 0.25, 3), "tIncr": (0.005, 0.01, 2)}) == rows


def test_a_latin_hypercube_over_threads_is_gesim_sweeps(model_file, tmp_path, cli):
    cli("sweep", model_file, "--vary", "l=0.05:0.3", "--vary", "r=0.08:0.12", "--design", "lhs",
        "--samples", "7", "--seed", "5", "--out", tmp_path / "cli")
    rows = gesim.load(model_file).sweep(vary={"l": (0.05, 0.3), "r": (0.08, 0.12)},
                                        design="lhs", samples=7, seed=5, threads=3,
                                        out=tmp_path / "py")
    assert len(rows) == 7
    assert ((tmp_path / "py" / "study.csv").read_bytes() ==
            (tmp_path / "cli" / "study.csv").read_bytes())
    # Each of the 7 strata of l holds one sample (the hypercube's defining property).
    strata = sorted(int((row["l"] - 0.05) / (0.25 / 7)) for row in rows)
    assert strata == list(range(7))


def test_a_variant_that_cannot_assemble_is_a_failed_row(model_file):
    rows = gesim.load(model_file).sweep(vary={"l": (0.05, 0.25, 3)})
    short, middle, long_ = rows
    # l = 0.05 < r: the rod group fails where r sin(2 pi t) first exceeds l.
    assert short["status"] == "failed"
    assert short["group"] == "rod"
    assert short["kind"] and short["reason"]
    t_star = math.asin(0.05 / R) / (2 * math.pi)
    assert t_star - STEP <= short["time"] <= t_star + STEP, short["time"]
    assert short["piston:max"] is None
    # Assembled: the piston spans [l - r, l + r] and ends at l + r (t = 0.5 and t = 1 are
    # steps).
    for row, l in ((middle, 0.15), (long_, 0.25)):
        assert row["status"] == "assembled" and row["group"] == "" and row["time"] is None
        assert row["piston:min"] == pytest.approx(l - R, abs=1e-9)
        assert row["piston:max"] == pytest.approx(l + R, abs=1e-9)
        assert row["piston:final"] == pytest.approx(l + R, abs=1e-9)
        assert row["max_residual"] < 1e-8


def test_a_limit_fails_the_variants_that_leave_it(model_file):
    rows = gesim.load(model_file).sweep(vary={"l": (0.15, 0.25, 2)},
                                        limits={"piston": (0.0, 0.3)})
    assert rows[0]["status"] == "assembled"  # piston <= 0.25
    assert rows[1]["status"] == "failed" and rows[1]["kind"] == "limit"  # reaches 0.35


def test_the_table_as_a_dataframe(model_file):
    pd = pytest.importorskip("pandas")
    frame = gesim.load(model_file).sweep(vary={"l": (0.05, 0.25, 3)}, as_dataframe=True)
    assert isinstance(frame, pd.DataFrame)
    assert list(frame["status"]) == ["failed", "assembled", "assembled"]
    assert list(frame.columns[:2]) == ["variant", "l"]


@pytest.mark.parametrize("kwargs, argument", [
    ({"vary": {}}, "vary"),
    ({"vary": [("l", 0.1, 0.2, 3)]}, "vary"),
    ({"vary": {"l": (0.1, 0.2)}}, "vary"),  # a grid needs a count
    ({"vary": {"l": (0.1, "x", 3)}}, "vary"),
    ({"vary": {"l": (0.1, 0.2, 2.5)}}, "vary"),
    ({"vary": {"l": (0.1, 0.2, 0)}}, "vary"),  # the library's refusal
    ({"vary": {"nope": (0.1, 0.2, 3)}}, "vary"),  # neither a parameter nor a setting
    ({"vary": {"l": (0.1, 0.2, 3)}, "design": "box"}, "design"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "samples": 4}, "samples"),
    ({"vary": {"l": (0.1, 0.2)}, "design": "lhs"}, "samples"),
    ({"vary": {"l": (0.1, 0.2)}, "design": "lhs", "samples": 0}, "samples"),
    ({"vary": {"l": (0.1, 0.2)}, "design": "lhs", "samples": 3, "seed": -1}, "seed"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "threads": 0}, "threads"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "limits": {"nope": (0, 1)}}, "limits"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "limits": {"piston": (1, 0)}}, "limits"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "backend": "nogroup=dense-small"}, "backend"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "progress": 3}, "progress"),
    ({"vary": {"l": (0.1, 0.2, 3)}, "trajectories": True}, "trajectories"),
])
def test_bad_arguments_are_named(model_file, kwargs, argument):
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.load(model_file).sweep(**kwargs)
    assert e.value.argument == argument, str(e.value)
    assert argument in str(e.value)


def test_an_incoherent_base_model_raises_model_error():
    m = gesim.loads(SLIDER_CRANK.replace("points: [B, C], length: l", "points: [B, Q], length: l"))
    with pytest.raises(gesim.ModelError):
        m.sweep(vary={"l": (0.1, 0.2, 2)})


def test_trajectories_are_kept_when_asked(model_file, tmp_path):
    gesim.load(model_file).sweep(vary={"l": (0.15, 0.25, 2)}, out=tmp_path / "s",
                                 trajectories=True)
    for k in (0, 1):
        assert (tmp_path / "s" / "variants" / str(k) / "trajectory.csv").is_file()
        assert (tmp_path / "s" / "variants" / str(k) / "summary.json").is_file()


def test_progress_counts_the_variants_and_raising_cancels(model_file, tmp_path):
    seen = []
    gesim.load(model_file).sweep(vary={"l": (0.15, 0.25, 4)},
                                 progress=lambda done, total, t: seen.append((done, total, t)))
    assert seen and seen[-1] == (4, 4, None)
    assert [d for d, _, _ in seen] == sorted(d for d, _, _ in seen)

    class Mine(Exception):
        pass

    def fail(done, total, t):
        raise Mine("from the callback")

    with pytest.raises(Mine):
        gesim.load(model_file).sweep(vary={"l": (0.15, 0.25, 40)}, progress=fail,
                                     out=tmp_path / "s")
    assert not (tmp_path / "s" / "study.csv").exists()  # a cancelled study writes no table


def test_sigint_interrupts_a_variant_mid_run(model_file, tmp_path):
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    # Three variants of 2e6 steps (seconds each) on one thread, interrupted after 0.2 s: the
    # study stops within the first variant and writes no table.
    m = gesim.loads(SLIDER_CRANK.replace("settings: {tEnd: 1, tIncr: 0.005}",
                                         "settings: {tEnd: 200, tIncr: 0.0001, "
                                         "trajectory: outputs}"))
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            m.sweep(vary={"l": (0.3, 0.35, 3)}, out=tmp_path / "s")
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert not (tmp_path / "s" / "study.csv").exists()
    # A variant alone takes seconds; stopping at its next step takes far less.
    full = time.monotonic()
    m.sweep(vary={"tEnd": (2, 2, 1)})  # a hundredth of it
    hundredth = time.monotonic() - full
    assert elapsed < 0.2 + 10 * hundredth + 1.0, (elapsed, hundredth)
