"""Editing a model with keyword arguments: the file format's rules and messages, the editing
actions' refusals, and a model built element by element that equals the generator's."""

import math

import numpy as np
import pytest

import gesim

HEADER = ("gesim: 1\nname: four-bar\ndescription: by hand\ndimension: 2\n")


def four_bar_by_hand():
    m = gesim.loads(HEADER)
    m.add_parameter("L1", 0.3)
    m.add_point("A", fixed=[0, 0])
    m.add_point("D", fixed=[0.9, 0])
    m.add_point("B", at=["L1", 0])
    m.add_point("C", at=[0.8999999999999999, 0.8])
    m.add_unit_vector("ex", fixed=[1, 0])
    m.add_constraint("crank_length", kind="distance", points=["A", "B"], length="L1")
    m.add_constraint("coupler_length", kind="distance", points=["B", "C"], length=1)
    m.add_constraint("rocker_length", kind="distance", points=["D", "C"], length=0.8)
    m.add_driver("crank_drive", kind="angle", a="ex", b=["A", "B"],
                 law={"type": "linear", "value": 0, "rate": 2 * math.pi})
    m.add_group("crank", unknowns=["B"], equations=["crank_length", "crank_drive"])
    m.add_group("dyad", unknowns=["C"], equations=["coupler_length", "rocker_length"],
                after=["crank"])
    m.add_output("C_y", kind="coordinate", point="C", axis="y")
    return m


def test_a_model_built_by_keywords_runs_as_the_generated_one():
    m = four_bar_by_hand()
    assert m.check() == []
    assert m.names("group") == ["crank", "dyad"]
    assert m.names("connection") == ["crank -> dyad"]
    ours = m.run(t_end=0.1)
    theirs = gesim.new("four-bar", t_end=0.1).run()
    assert ours.coordinates == theirs.coordinates
    assert np.array_equal(ours.q, theirs.q)
    assert np.array_equal(ours.outputs["C_y"], theirs.outputs["C_y"])
    # What was built survives the file format.
    assert gesim.loads(m.to_yaml()) == m


def test_parameters_drive_the_geometry():
    m = four_bar_by_hand()
    m.set_parameter("L1", 0.25)
    r = m.run(t_end=0.05)
    b = r.q[:, [r.coordinates.index("B.x"), r.coordinates.index("B.y")]]
    assert np.allclose(np.hypot(b[:, 0], b[:, 1]), 0.25, atol=1e-12)
    m.set_parameter("L1", "0.5 * 0.5")  # an expression, as in the file
    assert m.parameters["L1"] == pytest.approx(0.25)
    with pytest.raises(gesim.ArgumentError, match="nope"):
        m.set_parameter("nope", 1)


def test_motion_law_by_type_and_law_keywords():
    m = gesim.loads(HEADER)
    m.add_point("A", fixed=[0, 0])
    m.add_point("B", at=[0.3, 0])
    m.add_unit_vector("ex", fixed=[1, 0])
    m.add_constraint("crank_length", kind="distance", points=["A", "B"], length=0.3)
    m.add_driver("crank_drive", kind="angle", a="ex", b=["A", "B"], law="harmonic",
                 law_amplitude=0.5, law_frequency=2)
    assert "harmonic" in m.to_yaml() and "amplitude: 0.5" in m.to_yaml()
    r = m.run(t_end=0.25, t_incr=0.005)
    angle = np.arctan2(r.q[:, 1], r.q[:, 0])
    assert np.allclose(angle, 0.5 * np.sin(2 * r.t), atol=1e-9)  # frequency in rad/s


def test_refusals_carry_the_rules_messages():
    m = four_bar_by_hand()
    with pytest.raises(gesim.ArgumentError) as e:
        m.add_point("B", at=[1, 1])  # a used name
    assert "B" in str(e.value)
    with pytest.raises(gesim.ModelError) as e:
        m.add_point("E", at=[1, 2, 3])  # three coordinates in a planar model
    assert e.value.diagnostics and "E" in str(e.value)
    with pytest.raises(gesim.ModelError):
        m.add_constraint("bad", kind="nonesuch", points=["A", "B"])
    with pytest.raises(gesim.ArgumentError) as e:
        m.add_constraint("AX", kind="distance", points=["A", "X"], length=1)
    assert "X" in str(e.value)
    with pytest.raises(gesim.ArgumentError):
        m.add_point("F")  # neither at nor fixed


def test_remove_and_rename_follow_the_editing_rules():
    m = four_bar_by_hand()
    with pytest.raises(gesim.ArgumentError) as e:
        m.remove("B")  # constraints use it
    assert "crank_length" in str(e.value)
    assert set(m.users_of("B")) >= {"constraint crank_length", "constraint coupler_length"}
    m.rename("C", "C2")
    text = m.to_yaml()
    assert "C2" in text and "[B, C]" not in text and "point: C2" in text
    m.remove("C_y")
    assert m.names("output") == []
    m.remove("crank -> dyad", kind="connection")
    assert m.names("connection") == []
    with pytest.raises(gesim.ArgumentError, match="kind"):
        m.remove("B", kind="widget")
