"""Fixtures of the gesim module's tests: the CLI of the same build (GESIM_CLI, set by ctest) for
the cross-checks, and the source tree (GESIM_SOURCE_DIR) for its models and examples."""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GESIM_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
MODELS = SOURCE_DIR / "models"


@pytest.fixture
def cli():
    """Runs `gesim ARGS...` of this build; returns the completed process (raises on failure
    unless check=False)."""
    path = os.environ.get("GESIM_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("GESIM_CLI does not name the gesim binary of this build (run under ctest)")

    def run(*args, check=True, cwd=None):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if check and done.returncode != 0:
            raise AssertionError(f"gesim {' '.join(map(str, args))} failed "
                                 f"({done.returncode}): {done.stderr}")
        return done

    return run


def read_csv(path):
    """trajectory.csv as (header, rows of floats), parsed with Python's own float()."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:] if line]
    return header, rows
