"""Models from Python: reading, writing, the generators and the check's diagnostics."""

import pytest

import gesim
from conftest import MODELS


def test_round_trip_file_python_file_is_byte_equal(tmp_path, cli):
    # The CLI writes the canonical text; Python reads it and writes the same bytes.
    original = tmp_path / "stewart.yaml"
    cli("new", "stewart", "-o", original)
    copy = tmp_path / "copy.yaml"
    gesim.load(original).save(copy)
    assert copy.read_bytes() == original.read_bytes()


@pytest.mark.parametrize("path", sorted(MODELS.glob("*.yaml")), ids=lambda p: p.name)
def test_every_example_model_survives_save_and_load(path, tmp_path):
    m = gesim.load(path)
    saved = tmp_path / path.name
    m.save(saved)
    again = gesim.load(saved)
    assert again == m
    assert again.to_yaml() == m.to_yaml()
    assert gesim.loads(m.to_yaml()) == m
    assert again.file == str(saved)


@pytest.mark.parametrize("name", sorted(gesim.mechanisms()))
def test_every_generator_matches_gesim_new(name, cli):
    assert cli("new", name).stdout == gesim.new(name).to_yaml()
    assert not [d for d in gesim.new(name).check() if d.is_error]


def test_generator_options_are_the_documented_names(cli):
    ours = gesim.new("stewart", drive="legs", height=1.15, base_radius=0.9, t_end=0.5)
    theirs = cli("new", "stewart", "--drive", "legs", "--height", "1.15", "--base-radius", "0.9",
                 "--t-end", "0.5").stdout
    assert ours.to_yaml() == theirs
    four = gesim.new("four-bar", crank=0.25, assembly="crossed", crank_law="harmonic")
    assert four.to_yaml() == cli("new", "four-bar", "--crank", "0.25", "--assembly", "crossed",
                                 "--crank-law", "harmonic").stdout
    with pytest.raises(gesim.ModelError) as e:
        gesim.new("stewart", height=0.15)
    assert "leg_min" in str(e.value) and "leg-min" not in str(e.value)
    every = {name: set(info["options"]) for name, info in gesim.mechanisms().items()}
    assert {"t_end", "t_incr"} <= every["truck"]
    assert "base_radius" in every["stewart"]


def test_scenario_matches_gesim_new_scenario(cli):
    ours = gesim.scenario(numSG=3, dimT=20, dimSG=10, sparsity=50, pattern="banded",
                          routines=["solve", "add"], tEnd=0.02, seed=7, name="s3")
    theirs = cli("new", "scenario", "--numSG", "3", "--dimT", "20", "--dimSG", "10",
                 "--sparsity", "50", "--pattern", "banded", "--routines", "solve,add",
                 "--tEnd", "0.02", "--seed", "7", "--name", "s3").stdout
    assert ours.to_yaml() == theirs
    assert ours.synthetic
    assert gesim.new("scenario", numSG=3).to_yaml() == gesim.scenario(numSG=3).to_yaml()


def test_unknown_generator_and_option_raise_argument_error():
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("five-bar")
    assert "five-bar" in str(e.value)
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("four-bar", crank_lenght=1)
    assert "crank_lenght" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("four-bar", crank="long")
    assert "crank" in str(e.value) and "long" in str(e.value)
    assert isinstance(e.value, ValueError)
    # The option at fault is the library's ArgumentError::argument(), said in Python's spelling
    # in the message and in `argument`; `quantity` keeps gesim new's.
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("four-bar", crank_law="x")
    assert (e.value.argument, e.value.quantity) == ("crank_law", "crank-law")
    assert "for crank_law (" in str(e.value) and "crank-law" not in str(e.value)
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("stewart", piston_length=0.9)  # leg_min must exceed it
    assert (e.value.argument, e.value.quantity) == ("leg_min", "leg-min")
    assert "piston_length 0.9" in str(e.value) and "-length" not in str(e.value)
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("n-four-bar", n=0)  # the option "n" is not respelled inside "n-four-bar"
    assert e.value.argument == "n" and str(e.value).startswith("n-four-bar: bad value '0' for n")
    with pytest.raises(gesim.ArgumentError) as e:
        gesim.new("four-bar", crank_lenght=1)
    assert (e.value.argument, e.value.quantity) == ("crank_lenght", "crank-lenght")
    assert "crank_law" in str(e.value)  # the options listed in Python's spelling
    with pytest.raises(gesim.ArgumentError, match="sparsity"):
        gesim.scenario(sparsity=100)
    with pytest.raises(gesim.ArgumentError, match="numSG"):
        gesim.scenario(numSG="six")
    with pytest.raises(gesim.ArgumentError, match="numSg"):
        gesim.scenario(numSg=2)


def test_reader_errors_raise_model_error_with_file_and_line():
    text = "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n  - {name: B, at: [1]}\n"
    with pytest.raises(gesim.ModelError) as e:
        gesim.loads(text, file="bad.yaml")
    d = [x for x in e.value.diagnostics if x.is_error][0]
    assert d.file == "bad.yaml" and d.line == 5 and d.element == "B"
    assert e.value.line == 5 and e.value.element == "B" and e.value.file == "bad.yaml"
    assert str(d).startswith("bad.yaml:5: error:")


def test_missing_file_raises_input_error(tmp_path):
    with pytest.raises(gesim.InputError) as e:
        gesim.load(tmp_path / "none.yaml")
    assert "none.yaml" in str(e.value)
    assert isinstance(e.value, OSError)


def test_check_returns_every_diagnostic_as_objects():
    # A point no group owns and a constraint naming a point that does not exist.
    m = gesim.load(MODELS / "four-bar.yaml")
    text = m.to_yaml().replace("points: [B, C], length: 1", "points: [B, X], length: 1")
    bad = gesim.loads(text, file="fb.yaml")
    found = bad.check()
    errors = [d for d in found if d.is_error]
    assert errors, found
    assert any("X" in d.message for d in errors)
    first = errors[0]
    assert first.file == "fb.yaml" and first.line > 0 and first.severity == "error"
    assert first.element == "coupler_length"
    assert isinstance(first.hint, str)
    with pytest.raises(gesim.ModelError) as e:
        bad.raise_if_incoherent()
    assert e.value.diagnostics == found
    assert m.check() == []


def test_check_with_parameters_sees_the_values():
    m = gesim.load(MODELS / "four-bar-global.yaml")
    assert not [d for d in m.check() if d.is_error]
    # A crank longer than coupler + rocker allow cannot assemble at t = 0.
    found = m.check(set={"crank": 3.0})
    assert [d for d in found if d.is_error]
    with pytest.raises(gesim.ArgumentError, match="nope"):
        m.check(set={"nope": 1.0})


def test_every_public_function_has_a_docstring_and_a_stub():
    import pathlib
    stub = (pathlib.Path(gesim.__file__).parent / "__init__.pyi").read_text()
    for name in ["load", "loads", "new", "scenario", "mechanisms", "report"]:
        assert getattr(gesim, name).__doc__, name
        assert f"def {name}(" in stub, name
    for name, member in vars(gesim.Model).items():
        if callable(member) and not name.startswith("_"):
            assert member.__doc__, name
            assert f"def {name}(" in stub, name
    assert gesim.Result.to_pandas.__doc__ and gesim.__doc__
