"""model.run(): the trajectory against `gesim run`'s files, the errors and their fields,
KeyboardInterrupt, runs in threads, and no leak over many runs."""

import gc
import json
import os
import signal
import sys
import threading
import time
import tracemalloc

import numpy as np
import pytest

import gesim
from conftest import MODELS, read_csv

FAILING = {"crank": 0.45, "coupler": 0.5, "rocker": 0.5}  # |BD| > coupler + rocker at t ~ 0.45


def test_trajectory_equals_gesim_run_csv_to_the_last_digit(tmp_path, cli):
    model = tmp_path / "stewart.yaml"
    cli("new", "stewart", "--t-end", "0.1", "-o", model)
    cli("run", model, "--out", tmp_path / "out", "--progress", "none", "--set", "tIncr=0.002")
    header, rows = read_csv(tmp_path / "out" / "trajectory.csv")
    r = gesim.load(model).run(t_incr=0.002)
    assert r.columns == header
    assert r.table.shape == (len(rows), len(header))
    # %.17g round-trips a double: equal as numbers means equal to the last printed digit.
    assert np.array_equal(r.table, np.array(rows))
    assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(0.1)
    assert r.q.shape == (len(rows), len(r.coordinates))
    assert r.v.shape == r.q.shape and r.a.shape == r.q.shape
    q0 = header.index("q:" + r.coordinates[0])
    assert np.array_equal(r.q[:, 0], np.array(rows)[:, q0])
    cli_summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert r.summary["status"] == cli_summary["status"] == "ok"
    assert r.summary["steps_completed"] == cli_summary["steps_completed"]
    assert set(r.summary) == set(cli_summary)


def test_parameters_and_settings_as_gesim_run_set(tmp_path, cli):
    path = MODELS / "four-bar-global.yaml"
    out = tmp_path / "out"
    cli("run", path, "--out", out, "--progress", "none", "--set", "crank=0.25", "--set",
        "tEnd=0.5", "--set", "maxIterations=30")
    header, rows = read_csv(out / "trajectory.csv")
    r = gesim.load(path).run(set={"crank": 0.25, "maxIterations": 30}, t_end=0.5)
    assert np.array_equal(r.table, np.array(rows))
    # The crank point stays on its circle of the value set.
    bx, by = r.q[:, r.coordinates.index("B.x")], r.q[:, r.coordinates.index("B.y")]
    assert np.allclose(np.hypot(bx, by), 0.25, atol=1e-12)
    assert list(r.outputs) == ["rocker_angle"]
    column = np.array(rows)[:, header.index("q:rocker_angle")]
    assert np.array_equal(r.outputs["rocker_angle"], column)


def test_out_folder_keeps_the_files(tmp_path):
    r = gesim.new("four-bar", t_end=0.05).run(out=tmp_path / "o")
    header, rows = read_csv(tmp_path / "o" / "trajectory.csv")
    assert np.array_equal(r.table, np.array(rows))
    assert json.loads((tmp_path / "o" / "summary.json").read_text()) == r.summary


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = gesim.new("four-bar", t_end=0.01).run()
    frame = r.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == r.columns[1:]
    assert np.array_equal(frame.index.to_numpy(), r.t)


def test_solve_error_names_group_time_step_residual():
    m = gesim.load(MODELS / "four-bar-global.yaml")
    with pytest.raises(gesim.SolveError) as e:
        m.run(set=FAILING)
    err = e.value
    assert err.group == "C" and err.step > 0 and err.kind
    assert err.time == pytest.approx(err.step * 0.002)
    assert err.residual > 0
    assert "C" in str(err) and str(err.step) in str(err)
    assert err.result is not None and len(err.result) == err.step  # rows before the failure
    # At the failure the dyad cannot close: |B - D| > coupler + rocker.
    r = m.run(set=FAILING, on_failure="continue")
    assert r.status == "failures" and r.failures[0]["step"] == err.step
    assert r.failures[0]["group"] == "C"


def test_incoherent_model_raises_model_error():
    m = gesim.load(MODELS / "four-bar-global.yaml")
    with pytest.raises(gesim.ModelError) as e:
        m.run(set={"crank": 3.0})
    assert e.value.diagnostics and e.value.diagnostics[0].is_error


def test_argument_errors_name_python_arguments():
    m = gesim.new("four-bar", t_end=0.01)
    cases = [
        (dict(threads="2-1"), "threads"),
        (dict(threads=[(1, 1), (2, 1)]), "threads"),
        (dict(backend="sparse-nonesuch"), "backend"),
        (dict(backend="nogroup=dense-small"), "backend"),
        (dict(on_failure="maybe"), "on_failure"),
        (dict(set={"nope": 1}), "set"),
        (dict(set={"tEnd": "long"}), "set"),
        (dict(mode="fast"), "mode"),
        (dict(repetitions=0), "repetitions"),
    ]
    for kwargs, name in cases:
        with pytest.raises(gesim.ArgumentError) as e:
            m.run(**kwargs)
        text = str(e.value)
        assert name in text, (kwargs, text)
        assert "--" not in text, (kwargs, text)  # no CLI flags


def test_backend_reason_code():
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("four-bar", t_end=0.01).run(backend="nogroup=dense-small")
    assert e.value.reason == "backend-choice" and e.value.argument == "backend"


def test_threads_and_backend_choices_run():
    ref = gesim.new("four-bar", t_end=0.05).run()
    r = gesim.new("four-bar", t_end=0.05).run(threads="2x1", backend="sparse-klu",
                                             allow_oversubscription=True)
    assert r.summary["configuration"]["explicit_threads"] == 2
    assert np.allclose(r.table, ref.table, rtol=0, atol=1e-12)


def test_progress_sees_every_step():
    seen = []
    r = gesim.new("four-bar", t_end=0.05).run(progress=lambda s, n, t: seen.append((s, n, t)))
    assert [s for s, _, _ in seen] == list(range(1, 51))
    assert all(n == 50 for _, n, _ in seen)
    assert [t for _, _, t in seen] == pytest.approx(list(r.t[1:]))


def test_progress_raising_cancels_and_propagates(tmp_path):
    def stop(step, steps, t):
        if step == 10:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        gesim.new("four-bar").run(progress=stop, out=tmp_path / "o")
    # Nothing half-written: no trajectory, the summary says stopped.
    assert not (tmp_path / "o" / "trajectory.csv").exists()
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["status"] == "stopped"

    class Mine(Exception):
        pass

    def fail(step, steps, t):
        raise Mine("from the callback")

    with pytest.raises(Mine):
        gesim.new("four-bar").run(progress=fail)


def test_sigint_from_another_thread_interrupts_within_a_step(tmp_path):
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    db = tmp_path / "runs.db"
    # A run of seconds (1e5 steps of a Stewart platform), interrupted after 0.2 s.
    m = gesim.new("stewart", t_end=1.0)
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            m.run(t_incr=1e-5, set={"trajectory": "outputs"}, db=db, out=tmp_path / "o")
    finally:
        timer.cancel()
    assert time.monotonic() - start < 1.0  # the whole run takes seconds
    assert not (tmp_path / "o" / "trajectory.csv").exists()
    # A cancelled run is not stored: after one finished run the database holds that one.
    m.run(t_end=0.01, db=db)
    import sqlite3
    with sqlite3.connect(db) as c:
        assert c.execute("select count(*) from runs").fetchone()[0] == 1


def test_two_threads_run_concurrently_with_the_same_results():
    # Runs long enough (20 000 steps of a Stewart platform) that the two are in flight at once.
    m = gesim.new("stewart", t_end=2.0)
    reference = m.run(t_incr=1e-4)
    results, spans, errors = {}, {}, []

    def work(name):
        try:
            start = time.monotonic()
            results[name] = m.run(t_incr=1e-4)
            spans[name] = (start, time.monotonic())
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for r in results.values():
        assert np.array_equal(r.table, reference.table)
    # Both were in flight at once: each started before the other ended.
    (a0, a1), (b0, b1) = spans["a"], spans["b"]
    assert a0 < b1 and b0 < a1, spans


def test_the_gil_is_released_while_the_engine_runs():
    # A run of about a second in a thread (5e4 steps of a Stewart platform); the main thread
    # keeps running Python meanwhile. With the GIL held by the engine, the main thread would
    # stall for the whole run.
    m = gesim.new("stewart", t_end=1.0)
    done = threading.Event()
    worker = threading.Thread(
        target=lambda: (m.run(t_incr=2e-5, set={"trajectory": "outputs"}), done.set()))
    stamps = []
    start = time.monotonic()
    worker.start()
    while worker.is_alive():
        stamps.append(time.monotonic())
    worker.join()
    assert done.is_set()
    duration = time.monotonic() - start
    gaps = np.diff(np.array([start] + stamps))
    assert duration > 0.2, duration  # the run is long enough to see a stall
    assert gaps.max() < 0.5 * duration, (gaps.max(), duration)


def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def test_no_leak_over_ten_thousand_runs():
    m = gesim.new("four-bar", t_end=0.003)  # 3 steps: the run's fixed costs dominate
    for _ in range(300):
        m.run()
    gc.collect()
    refs = sys.getrefcount(m)
    objects = len(gc.get_objects())
    rss = rss_kib()
    for _ in range(10000):
        r = m.run()
    del r
    gc.collect()
    assert sys.getrefcount(m) == refs
    assert len(gc.get_objects()) - objects < 50
    # The C++ side: what stays would be >= the arrays and strings of a run (~1 KB) each time.
    assert rss_kib() - rss < 4 * 1024
    # Python allocations over 1000 more runs, traced.
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for _ in range(1000):
        r = m.run()
    del r
    gc.collect()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename")
                if "tracemalloc" not in str(s.traceback))
    assert grown < 50_000, grown


def test_an_unusable_out_folder_names_the_argument(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(gesim.InputError) as e:
        gesim.new("four-bar", t_end=0.01).run(out=blocker / "sub")
    assert "out=" in str(e.value) and "--out" not in str(e.value)


def test_backend_auto_wins_over_the_config_and_none_keeps_it():
    text = gesim.new("four-bar", t_end=0.01).to_yaml() + "config: {backend: sparse-klu}\n"
    m = gesim.loads(text)
    kept = m.run().summary["configuration"]["backends"]
    assert {b["backend"] for b in kept} == {"sparse-klu"} and all("choice" not in b for b in kept)
    auto = m.run(backend="auto").summary["configuration"]["backends"]
    # the four-bar's 2 x 2 groups are small: auto takes dense-small without calibrating
    assert [b["choice"]["reason"] for b in auto] == ["small"] * len(auto)
    assert {b["backend"] for b in auto} == {"dense-small"}
