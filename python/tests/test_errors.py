"""Bad input: library errors as graspwell.errors exceptions with the file and field;
wrong Python types, shapes and dtypes as TypeError/ValueError naming the argument."""

import numpy as np
import pytest

import graspwell as gw

from conftest import ROOT

TABLE = ROOT / "examples/paper_table1.toml"
TASK = ROOT / "examples/paper_task.toml"


@pytest.fixture(scope="module")
def sc():
    return gw.Scenario.from_file(TABLE)


def test_missing_file():
    with pytest.raises(gw.FileError) as e:
        gw.Scenario.from_file("/nonexistent/scenario.toml")
    assert isinstance(e.value, ValueError) and isinstance(e.value, gw.GraspwellError)
    assert e.value.file == "/nonexistent/scenario.toml"
    assert "cannot read file" in str(e.value)


def test_bad_field_names_file_and_field(tmp_path):
    text = TABLE.read_text().replace("alpha_cap = 1000.0 ", "alpha_cap = -5.0 ")
    p = tmp_path / "bad.toml"
    p.write_text(text.replace('hand = "../robots/', f'hand = "{ROOT}/robots/'))
    with pytest.raises(gw.InputError) as e:
        gw.Scenario.from_file(p)
    assert e.value.file == str(p)
    assert e.value.field == "analysis.alpha_cap"
    assert str(e.value).startswith(f"{p}: analysis.alpha_cap: ")


def test_bad_toml_text_names_path():
    with pytest.raises(gw.InputError) as e:
        gw.Scenario.from_toml("hand = 3\n", path=str(TABLE))
    assert e.value.file == str(TABLE)


def test_bad_task_names_task(sc, tmp_path):
    t = tmp_path / "t.toml"
    t.write_text("[[direction]]\nname = 'x'\nforce = [0.0, 0.0, 0.0]\nrequired = 1.0\n")
    with pytest.raises(gw.InputError) as e:
        gw.optimize_squeeze(sc, t)
    assert e.value.file == str(t)


def test_direction_index_out_of_range(sc):
    with pytest.raises(gw.InputError) as e:
        sc.alpha_max(6)
    assert e.value.field == "direction"
    with pytest.raises(ValueError):
        sc.alpha_max(-1)


def test_variant_out_of_range(sc):
    with pytest.raises(gw.InputError) as e:
        sc.preload(variant=2)
    assert e.value.field == "variant"


@pytest.mark.parametrize(
    "direction, exc",
    [
        ("up", TypeError),
        ([1.0, 2.0], ValueError),
        (np.zeros((3, 1)), ValueError),
        ([1.0, float("nan"), 0.0], ValueError),
        (np.array([1, 0, 0], dtype=complex), TypeError),
        (np.array([True, False, True]), TypeError),
        ([[1.0], [2.0, 3.0]], ValueError),
        (None, TypeError),
        (1.5, ValueError),
    ],
)
def test_bad_direction_types(sc, direction, exc):
    with pytest.raises(exc) as e:
        sc.alpha_max(direction)
    assert "direction" in str(e.value)


def test_zero_direction_refused_by_library(sc):
    with pytest.raises(gw.InputError) as e:
        sc.alpha_max([0.0, 0.0, 0.0])
    assert e.value.field == "direction"


@pytest.mark.parametrize(
    "kw, exc, name",
    [
        ({"budget": 0}, ValueError, "budget"),
        ({"budget": 1.5}, TypeError, "budget"),
        ({"threads": 0}, ValueError, "threads"),
        ({"threads": 5000}, gw.InputError, "threads"),
        ({"top": True}, TypeError, "top"),
        ({"seed": -1}, ValueError, "seed"),
        ({"progress": 3}, TypeError, "progress"),
    ],
)
def test_bad_plan_arguments(kw, exc, name):
    with pytest.raises(exc) as e:
        gw.plan(ROOT / "examples/paper_plan.toml", TASK, **kw)
    assert name in str(e.value)


def test_bad_path_type():
    with pytest.raises(TypeError) as e:
        gw.plan(ROOT / "examples/paper_plan.toml", 42)
    assert "task" in str(e.value)
    with pytest.raises(TypeError):
        gw.load_hand(None)


def test_bad_hand_inputs():
    with pytest.raises(gw.InputError) as e:
        gw.load_hand(ROOT / "robots/paper_hand.urdf")
    assert e.value.field == "tips"
    with pytest.raises(gw.InputError) as e:
        gw.load_hand(ROOT / "robots/paper_hand.urdf", tips=["no_such_link"])
    assert e.value.field == "tips[0]"
    with pytest.raises(ValueError):
        gw.load_hand(ROOT / "robots/paper_hand.urdf", tips=[("f1_distal", [0.0, np.inf, 0.0])])


def test_from_dict_bad_types():
    with pytest.raises(TypeError):
        gw.Scenario.from_dict([1, 2])
    with pytest.raises(TypeError) as e:
        gw.Scenario.from_dict({"object": {"position": object()}})
    assert "object.position" in str(e.value)
    with pytest.raises(gw.InputError):
        gw.Scenario.from_dict({"hand": "nowhere.toml"})


def test_scenario_not_constructible_directly():
    with pytest.raises(TypeError):
        gw.Scenario("examples/paper_table1.toml")
