"""Every example of examples/python runs to the end with this build's module."""

import os
import subprocess
import sys

import pytest

import gesim
from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run_example(name, *args, cwd):
    # The package this test imported, wherever the example runs.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(gesim.__file__)))
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_every_example_has_a_test():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == [
        "autotuning_session.py", "four_bar_coupler_curve.py", "stewart_design_study.py",
        "stewart_workspace.py"]


def test_four_bar_coupler_curve(tmp_path):
    out = run_example("four_bar_coupler_curve.py", tmp_path, cwd=tmp_path)
    assert "coupler curve: 201 points" in out
    closes = float(out.split("closes within ")[1].split()[0])
    assert closes < 1e-9  # one crank turn comes back to the start
    try:
        import matplotlib  # noqa: F401
        assert (tmp_path / "coupler_curve.png").exists()
    except ImportError:
        assert "no plot" in out


def test_stewart_workspace(tmp_path):
    out = run_example("stewart_workspace.py", 3, cwd=tmp_path)
    reachable = int(out.split("reachable: ")[1].split()[0])
    # The home pose with no motion is reachable; the largest amplitudes (0.6 m heave) are not.
    assert 1 <= reachable < 9
    assert out.splitlines()[2].split()[1] != "-"


def test_autotuning_session(tmp_path):
    out = run_example("autotuning_session.py", tmp_path / "a.db", cwd=tmp_path)
    assert "autotuning chose E=1 I=1" in out
    assert "table 5: model=scenario" in out
    assert (tmp_path / "a.db").exists()


def test_stewart_design_study(tmp_path):
    out = run_example("stewart_design_study.py", 3, tmp_path / "study", cwd=tmp_path)
    assembled = int(out.split("assembled: ")[1].split()[0])
    # No motion keeps every leg within its limits; 0.4 m of heave with 30 deg of roll does not.
    assert 1 <= assembled < 9
    grid = out.splitlines()[2:5]
    assert grid[0].split()[1] != "-" and grid[2].split()[-1] == "-"
    assert "limit at t = " in out
    # OUT holds the study's table: one row per variant of the 3 x 3 grid.
    csv_text = (tmp_path / "study" / "study.csv").read_text()
    assert csv_text.splitlines()[0].startswith("variant,heave_amp,roll_amp,status,")
    assert len(csv_text.splitlines()) == 1 + 9
