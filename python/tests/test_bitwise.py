"""Python results equal the Rust command line's --json output bit for bit on the bundled
scenarios: the JSON text of each call is the CLI's, and the values reached through the
Python objects (per-call alpha_max, NumPy arrays) equal the floats parsed from the CLI's
text exactly (Python parses shortest-repr decimal text to the same f64)."""

import json
import os

import numpy as np
import pytest

import graspwell as gw

from conftest import run_cli

TABLES = ["examples/paper_table1.toml", "examples/paper_fig4.toml"]


@pytest.fixture(autouse=True)
def at_root(root, monkeypatch):
    # Relative paths as the CLI gets them, so the "scenario" fields agree too.
    monkeypatch.chdir(root)


@pytest.mark.parametrize("linear", [False, True])
@pytest.mark.parametrize("scenario", TABLES)
def test_evaluate_equals_cli(cli, scenario, linear):
    args = ["evaluate", scenario, "--json"] + (["--linear"] if linear else [])
    text = run_cli(cli, *args)
    table = gw.Scenario.from_file(scenario).evaluate(linear=linear)
    assert table.to_json() == text
    ref = json.loads(text)
    got = table.alpha_max()
    want = np.array([[c["alpha_max"] for c in row] for row in ref["cells"]])
    assert got.shape == want.shape
    assert np.array_equal(got, want)
    for row, rrow in zip(table.cells, ref["cells"]):
        for c, r in zip(row, rrow):
            assert c.binding_label == r["binding_label"]
            assert np.array_equal(c.limit.f_c, np.array(r["limit"]["f_c"]))
            assert np.array_equal(c.limit.q, np.array(r["limit"]["q"]))
            assert c.limit.energy == r["limit"]["energy"]


@pytest.mark.parametrize("linear", [False, True])
def test_alpha_max_per_call_equals_cli_table(cli, linear):
    """Each alpha_max call (its own workspace, the cached preload) reproduces the CLI's
    table cell, and a direction given as a vector equals the same direction by index."""
    scenario = "examples/paper_table1.toml"
    ref = json.loads(run_cli(cli, "evaluate", scenario, "--json", *(["--linear"] if linear else [])))
    sc = gw.Scenario.from_file(scenario)
    with open(scenario, "rb") as f:
        import tomllib

        dirs = tomllib.load(f)["direction"]
    for v in range(len(sc.variants)):
        for i in range(len(sc.directions)):
            cell = ref["cells"][i][v]
            r = sc.alpha_max(i, linear=linear, variant=v)
            assert r.alpha_max == cell["alpha_max"]
            assert r.binding.to_dict() == cell["binding"]
            assert np.array_equal(r.limit.torques, np.array(cell["limit"]["torques"]))
            rv = sc.alpha_max(np.array(dirs[i]["force"]), linear=linear, variant=v)
            assert rv.alpha_max == cell["alpha_max"]
        allr = sc.alpha_max_all(linear=linear, variant=v)
        assert [r.alpha_max for r in allr] == [ref["cells"][i][v]["alpha_max"] for i in range(len(dirs))]


def test_preload_forces_equal_cli(cli):
    scenario = "examples/paper_table1.toml"
    ref = json.loads(run_cli(cli, "evaluate", scenario, "--json"))
    sc = gw.Scenario.from_file(scenario)
    for v in range(len(sc.variants)):
        pre = sc.preload(variant=v)
        assert np.array_equal(pre.f_c, np.array(ref["preload_forces"][v]))
        assert pre.q.shape == (9,) and pre.q_ref.shape == (9,)
        # Internal forces carry no net wrench (docs/model.md section 4).
        assert pre.net_wrench < 1e-9 * np.abs(pre.f_c).max()
        # R_OC are rotations.
        for r in pre.r_oc:
            assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)


def test_plan_equals_cli(cli, tmp_path):
    args = ["--budget", "48", "--seed", "3", "--top", "4"]
    out = tmp_path / "best.json"
    text = run_cli(cli, "plan", "examples/paper_plan.toml", "--task", "examples/paper_task.toml", "--json", "--out", str(out), *args)
    r = gw.plan("examples/paper_plan.toml", "examples/paper_task.toml", budget=48, seed=3, top=4)
    assert r.to_json() == text
    assert r.out_file_json() == out.read_text()
    ref = json.loads(text)
    assert r.score == ref["best"]["score"]
    assert np.array_equal(r.alpha_max(), np.array([d["alpha_max"] for d in ref["best"]["directions"]]))
    assert len(r.top) == 4


def test_optimize_squeeze_equals_cli(cli):
    text = run_cli(cli, "optimize-squeeze", "examples/paper_table1.toml", "--task", "examples/paper_task.toml", "--json")
    r = gw.optimize_squeeze("examples/paper_table1.toml", "examples/paper_task.toml")
    ref = json.loads(text)
    got = json.loads(r.to_json())
    # The solver's wall time is the one field that differs between two runs.
    for d in (ref, got):
        d["solver"].pop("solve_time")
    assert got == ref
    assert r.margin == ref["margin"]
    assert np.array_equal(r.f_int.ravel(), np.array(ref["f_int"]))


def test_from_dict_equals_file(root):
    """A scenario from Python data (NumPy arrays for the vectors) is the file's scenario."""
    import tomllib

    path = "examples/paper_table1.toml"
    with open(path, "rb") as f:
        data = tomllib.load(f)
    data["object"]["position"] = np.array(data["object"]["position"])
    for d in data["direction"]:
        d["force"] = np.asarray(d["force"], dtype=np.float64)
    a = gw.Scenario.from_dict(data, path=path).evaluate()
    b = gw.Scenario.from_file(path).evaluate()
    assert a.to_json() == b.to_json()


def test_hand_equals_cli(cli):
    ref = json.loads(run_cli(cli, "hand", "robots/paper_hand.toml", "--json"))
    h = gw.load_hand("robots/paper_hand.toml")
    assert h.joints == ref["joint_order"]
    assert np.array_equal(h.lower, [j["lower"] for j in ref["joints"]])
    assert np.array_equal(h.upper, [j["upper"] for j in ref["joints"]])
    assert np.array_equal(h.kp, [j["kp"] for j in ref["joints"]])
    bare = gw.load_hand("robots/paper_hand.urdf", tips=["f1_distal", ("f2_distal", [0.0, 0.0, 0.03])])
    assert bare.fingers == ["f1_distal", "f2_distal"]


def test_variant_overrides_reach_every_call(root):
    """A column's overrides ([[variant]]: Young modulus, squeeze, friction scale) apply
    to the per-call preload and alpha_max exactly as to the library's table, and they
    change the result (so the comparison is not between two unmodified grasps)."""
    import tomllib

    path = "examples/paper_table1.toml"
    with open(path, "rb") as f:
        data = tomllib.load(f)
    data["variant"] = [
        {"label": "alu, lambda 12", "young_modulus": 69.0e9, "lambda": 12.0},
        {"label": "alu, slippery", "young_modulus": 69.0e9, "mu_scale": 0.8},
    ]
    sc = gw.Scenario.from_dict(data, path=path)
    assert sc.variants == ["alu, lambda 12", "alu, slippery"]
    table = sc.evaluate()
    cells = table.alpha_max()
    for v in range(2):
        for i in range(len(sc.directions)):
            assert sc.alpha_max(i, variant=v).alpha_max == cells[i, v]
    assert max(sc.preload(variant=0).f_c[:, 2]) == pytest.approx(12.0, rel=1e-12)
    assert not np.array_equal(cells[:, 0], cells[:, 1])
