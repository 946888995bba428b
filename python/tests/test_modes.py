"""Synthetic scenarios and the four modes; the report tables against `gesim report`."""

import csv
import io
import json

import pytest

import gesim


def small():
    return gesim.scenario(numSG=2, dimT=8, dimSG=8, tEnd=0.005)


def test_simple_run_of_a_scenario_has_its_summary(tmp_path, cli):
    r = small().run()
    assert r.status == "ok" and len(r) == 0  # no trajectory: the summary says all
    s = r.summary
    assert s["scenario"]["numSG"] == 2 and s["scenario"]["dimT"] == 8
    assert s["steps_completed"] == 5 and [g["name"] for g in s["groups"]] == ["T", "SG1", "SG2"]
    path = tmp_path / "s.yaml"
    small().save(path)
    cli("run", path, "--out", tmp_path / "out", "--progress", "none")
    theirs = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert set(theirs) == set(s)
    assert theirs["scenario"] == s["scenario"]


def test_normal_training_autotuning_and_the_report(tmp_path, cli):
    db = tmp_path / "runs.db"
    m = small()
    progress = []
    normal = m.run(mode="normal", db=db, repetitions=1, threads=["1x1"],
                   backend=["dense-small", "sparse-klu"],
                   progress=lambda done, planned, t: progress.append((done, planned, t)))
    assert normal.mode == "normal" and normal.ok
    assert normal.planned == 2 and normal.ran == 2 and len(normal.runs) == 2
    assert normal.best["wall_seconds"] == min(r["wall_seconds"] for r in normal.runs)
    assert progress[-1][:2] == (2, 2) and progress[-1][2] is None
    again = m.run(mode="normal", db=db, repetitions=1, threads=["1x1"],
                  backend=["dense-small", "sparse-klu"])
    assert again.skipped == 2 and again.ran == 0  # resumed: stored runs are not repeated

    training = m.run(mode="training", db=db, repetitions=1, threads=["1x1"],
                     backend=["dense-small", "sparse-klu"])
    assert training.ok and training.samples > 0
    tuned = m.run(mode="autotuning", db=db, threads=["1x1"], backend=["dense-small",
                                                                       "sparse-klu"])
    assert tuned.ok and tuned.chosen.startswith("E=1 I=1")
    assert tuned.record["predicted_seconds"] > 0

    for table in (2, 3, 5):
        rows = gesim.report(db, table=table)
        theirs = cli("report", "--db", db, "--table", table, "--format", "csv").stdout
        parsed = list(csv.reader(io.StringIO(theirs)))
        assert [list(r.values()) for r in rows] == [p[1:] for p in parsed[1:]], table
        assert rows and list(rows[0]) == parsed[0][1:]
    assert gesim.report(db, table=5)[0]["autotuned"] == tuned.record["configuration"]


def test_mode_and_report_errors_name_the_arguments(tmp_path):
    with pytest.raises(gesim.ArgumentError, match="table"):
        gesim.report(tmp_path / "x.db", table=4)
    with pytest.raises(gesim.InputError):
        gesim.report(tmp_path / "missing.db", table=3)
    with pytest.raises(gesim.ArgumentError) as e:
        small().run(mode="autotuning", db=tmp_path / "empty.db")
    assert e.value.reason == "no-training-samples" and "mode" in str(e.value)


def test_report_as_dataframe(tmp_path):
    pd = pytest.importorskip("pandas")
    db = tmp_path / "r.db"
    small().run(mode="normal", db=db, repetitions=1, threads=["1x1"])
    frame = gesim.report(db, table=3, as_dataframe=True)
    rows = gesim.report(db, table=3)
    assert isinstance(frame, pd.DataFrame) and len(frame) == len(rows) > 0
    assert list(frame.columns) == list(rows[0])
    assert frame.to_dict("records") == rows


def test_an_interrupted_sweep_keeps_only_complete_runs_and_resumes(tmp_path):
    db = tmp_path / "runs.db"
    m = small()
    choices = dict(repetitions=1, threads=["1x1"], backend=["dense-small", "sparse-klu"])

    def stop_after_first(done, planned, t):
        if done == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        m.run(mode="normal", db=db, progress=stop_after_first, **choices)
    resumed = m.run(mode="normal", db=db, **choices)
    assert resumed.skipped == 1 and resumed.ran == 1 and len(resumed.runs) == 2
