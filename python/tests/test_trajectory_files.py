"""Trajectory files of either format: a trajectory.h5 gesim wrote opens in h5py with the same
numbers and column names as the run's trajectory.csv, and gesim.read_trajectory reads both
formats (a file or a results folder) as a Result."""

import json
import numpy as np
import pytest

import gesim
from conftest import MODELS, read_csv

h5py = pytest.importorskip("h5py", reason="h5py is not installed (apt-get install python3-h5py)")


def bits(a):
    """The doubles' bit patterns: equal arrays of these are equal to the last bit."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture
def run_folders(tmp_path):
    """The same run twice: written as trajectory.csv, and as trajectory.h5 (trajectoryFormat:
    hdf5; the model's text and the summary as attributes)."""
    model = MODELS / "four-bar.yaml"
    gesim.load(model).run(t_end=0.3, out=tmp_path / "csv")
    gesim.load(model).run(t_end=0.3, out=tmp_path / "h5", set={"trajectoryFormat": "hdf5"})
    return tmp_path / "csv", tmp_path / "h5", model


def without_write_time(summary):
    """A summary without timings.write_s: the file keeps its summary from before its own last
    write was timed."""
    summary["timings"].pop("write_s", None)
    return summary


def test_h5py_reads_the_numbers_and_names_of_the_csv(run_folders):
    csv, h5, model = run_folders
    header, rows = read_csv(csv / "trajectory.csv")  # Python's own float()
    with h5py.File(h5 / "trajectory.h5", "r") as f:
        d = f["trajectory"]
        assert d.dtype == np.float64
        assert d.shape == (len(rows), len(header))
        assert d.maxshape == (None, len(header))  # extensible along the rows
        assert d.chunks is not None
        assert list(d.attrs["columns"]) == header
        assert len(d.attrs["units"]) == len(header) and d.attrs["units"][0] == "s"
        # The model as it ran (its settings overridden): gesim's own text of it, which loads.
        ran = gesim.loads(d.attrs["model"])
        assert ran.name == gesim.load(model).name
        assert ran.to_yaml() == d.attrs["model"] and "trajectoryFormat: hdf5" in d.attrs["model"]
        assert without_write_time(json.loads(d.attrs["summary"])) == without_write_time(
            json.loads((h5 / "summary.json").read_text()))
        assert int(d.attrs["format_version"]) == 1
        data = d[...]
    assert np.array_equal(bits(data), bits(np.array(rows)))


def test_read_trajectory_reads_both_formats_as_a_result(run_folders):
    csv, h5, _ = run_folders
    from_csv = gesim.read_trajectory(csv / "trajectory.csv")
    from_h5 = gesim.read_trajectory(h5 / "trajectory.h5")
    with h5py.File(h5 / "trajectory.h5", "r") as f:
        independent = f["trajectory"][...]
        names = list(f["trajectory"].attrs["columns"])
    assert from_h5.columns == from_csv.columns == names
    assert np.array_equal(bits(from_h5.table), bits(independent))
    assert np.array_equal(bits(from_csv.table), bits(independent))
    # The summary (the HDF5 attribute; summary.json beside the CSV) tells outputs from
    # coordinates, as a run's Result does. (Two runs: their timings differ.)
    for key in ("status", "steps", "outputs"):
        assert from_h5.summary[key] == from_csv.summary[key], key
    assert from_h5.summary["status"] == "ok"
    assert set(from_h5.outputs) == set(from_h5.summary["outputs"]) != set()
    assert from_h5.coordinates == from_csv.coordinates
    assert not set(from_h5.coordinates) & set(from_h5.outputs)
    assert np.array_equal(from_h5.t, independent[:, 0])
    assert from_h5.q.shape == (len(independent), len(from_h5.coordinates))
    # A results folder: its trajectory, whichever the format.
    assert np.array_equal(bits(gesim.read_trajectory(h5).table), bits(independent))
    assert gesim.read_trajectory(csv).columns == names


def test_read_trajectory_errors_name_the_file(tmp_path):
    text = tmp_path / "trajectory.h5"
    text.write_text("t,q:x\n0,1\n")
    with pytest.raises(gesim.InputError, match="trajectory.h5: not an HDF5 file"):
        gesim.read_trajectory(text)
    (tmp_path / "empty").mkdir()
    with pytest.raises(gesim.InputError, match="no trajectory.csv or trajectory.h5"):
        gesim.read_trajectory(tmp_path / "empty")
    with pytest.raises(gesim.InputError, match="missing.csv"):
        gesim.read_trajectory(tmp_path / "missing.csv")
