"""The typed result classes: each attribute holds the value of the command line's --json
text (parsed independently by Python's json module) exactly, vectors and matrices as
read-only float64 NumPy arrays of the documented shapes; the classes are frozen, print
a short repr, and to_dict() is the JSON's data (json.dumps of it parses back to the
same values)."""

import json

import numpy as np
import pytest

import graspwell as gw

from conftest import run_cli

TABLE = "examples/paper_table1.toml"
PLAN = "examples/paper_plan.toml"
TASK = "examples/paper_task.toml"


@pytest.fixture(autouse=True)
def at_root(root, monkeypatch):
    monkeypatch.chdir(root)


def is_array(a, shape):
    """A read-only float64 array of this shape."""
    assert isinstance(a, np.ndarray), type(a)
    assert a.dtype == np.float64
    assert a.shape == shape, (a.shape, shape)
    assert not a.flags.writeable
    return True


@pytest.fixture(scope="module")
def cells(cli):
    return json.loads(run_cli(cli, "evaluate", TABLE, "--json"))["cells"]


def test_alpha_max_result_typed(cells):
    sc = gw.Scenario.from_file(TABLE)
    n, nq = len(sc.contact_fingers), len(sc.hand.joints)
    r = sc.alpha_max(0)
    ref = cells[0][0]
    assert isinstance(r, gw.AlphaMaxResult)
    assert r.alpha_max == ref["alpha_max"]
    assert r.mode == "continuation" and sc.alpha_max(0, linear=True).mode == "linear"
    assert isinstance(r.binding, gw.Constraint)
    assert (r.binding.kind, r.binding.contact, r.binding.joint) == (
        ref["binding"]["kind"],
        ref["binding"]["contact"],
        ref["binding"]["joint"],
    )
    assert r.contact == ref["binding"]["contact"]
    assert [a.to_dict() for a in r.active] == ref["active"]
    # The binding constraint is among the active ones, and equal constraints are one
    # key in a set.
    assert r.binding in r.active and len({r.binding, *r.active}) == len(r.active)
    lim = r.limit
    assert isinstance(lim, gw.LimitState)
    assert is_array(lim.f_c, (n, 3)) and np.array_equal(lim.f_c, np.array(ref["limit"]["f_c"]))
    assert is_array(lim.q, (nq,)) and np.array_equal(lim.q, ref["limit"]["q"])
    assert is_array(lim.torques, (nq,)) and np.array_equal(lim.torques, ref["limit"]["torques"])
    assert is_array(lim.displacement, (3,)) and np.array_equal(lim.displacement, ref["limit"]["displacement"])
    assert is_array(lim.rotation, (3,)) and np.array_equal(lim.rotation, ref["limit"]["rotation"])
    assert (lim.energy, lim.work) == (ref["limit"]["energy"], ref["limit"]["work"])
    assert r.unresisted is None and ref["unresisted"] is None
    # to_dict: the CLI's cell (binding_label and the library's fields) plus the mode.
    d = r.to_dict()
    assert d.pop("mode") == "continuation"
    assert d == ref
    assert json.loads(json.dumps(r.to_dict())) == r.to_dict()
    assert "alpha_max=" in repr(r) and ref["binding_label"] in repr(r)


def test_results_are_frozen():
    sc = gw.Scenario.from_file(TABLE)
    r = sc.alpha_max(0)
    with pytest.raises(AttributeError):
        r.alpha_max = 1.0
    with pytest.raises(ValueError):
        r.limit.f_c[0, 0] = 1.0  # read-only array
    pre = sc.preload()
    with pytest.raises(AttributeError):
        pre.q = np.zeros(9)
    with pytest.raises(TypeError):
        gw.AlphaMaxResult()  # made by the library only


def test_preload_typed(cli):
    sc = gw.Scenario.from_file(TABLE)
    ref = json.loads(run_cli(cli, "evaluate", TABLE, "--json"))
    n, nq = len(sc.contact_fingers), len(sc.hand.joints)
    pre = sc.preload()
    for name, shape in [
        ("q_placed", (nq,)),
        ("q", (nq,)),
        ("q_ref", (nq,)),
        ("f_c", (n, 3)),
        ("f_hat", (n, 3)),
        ("p_wo", (3,)),
        ("r_wo", (3, 3)),
        ("p_oc", (n, 3)),
        ("r_oc", (n, 3, 3)),
        ("untracked", (n,)),
    ]:
        assert is_array(getattr(pre, name), shape), name
    assert np.array_equal(pre.f_c, ref["preload_forces"][0])
    assert np.array_equal(pre.untracked, ref["preload_untracked"][0])
    assert (pre.ik_tolerance, pre.track_tolerance) == (ref["ik_tolerance"], ref["track_tolerance"])
    # R_WO is a rotation; f_hat is the pattern whose largest normal component is 1.
    assert np.allclose(pre.r_wo @ pre.r_wo.T, np.eye(3), atol=1e-12)
    assert np.isclose(pre.f_hat[:, 2].max(), 1.0, rtol=0, atol=1e-12)
    d = pre.to_dict()
    assert json.loads(json.dumps(d)) == d
    for k, v in d.items():
        got = getattr(pre, k)
        assert np.array_equal(np.asarray(got), np.asarray(v)), k
    assert repr(pre).startswith(f"Preload(contacts={n}, joints={nq}")


def test_table_typed(cli):
    text = run_cli(cli, "evaluate", TABLE, "--json")
    ref = json.loads(text)
    t = gw.Scenario.from_file(TABLE).evaluate()
    assert t.to_dict() == ref
    assert (t.directions, t.variants, t.mode, t.squeeze_lambda) == (
        ref["directions"],
        ref["variants"],
        ref["mode"],
        ref["lambda"],
    )
    nd, nv, n = len(t.directions), len(t.variants), len(ref["preload_forces"][0])
    assert is_array(t.alpha_max(), (nd, nv))
    assert is_array(t.preload_forces, (nv, n, 3))
    assert np.array_equal(t.preload_forces, ref["preload_forces"])
    assert is_array(t.preload_untracked, (nv, n))
    assert t.cells[2][1].alpha_max == ref["cells"][2][1]["alpha_max"]


def test_optimize_squeeze_typed(cli):
    ref = json.loads(run_cli(cli, "optimize-squeeze", TABLE, "--task", TASK, "--json"))
    r = gw.optimize_squeeze(TABLE, TASK)
    assert isinstance(r, gw.SqueezeResult)
    assert r.status == ref["status"] and r.has_solution and r.infeasibility is None
    m = len(ref["alpha"])
    assert is_array(r.f_int, (len(ref["f_int"]) // 3, 3)) and np.array_equal(r.f_int.ravel(), ref["f_int"])
    assert is_array(r.alpha, (m,)) and np.array_equal(r.alpha, ref["alpha"])
    assert is_array(r.alpha_linear, (m,)) and np.array_equal(r.alpha_linear, ref["alpha_linear"])
    assert is_array(r.y, (len(ref["y"]),)) and np.array_equal(r.y, ref["y"])
    assert [b.to_dict() for b in r.binding] == ref["binding"]
    assert (r.margin, r.squeeze_lambda, r.energy) == (ref["margin"], ref["lambda"], ref["energy"])
    assert len(r.directions) == m
    d = r.to_dict()
    d["solver"].pop("solve_time")
    ref["solver"].pop("solve_time")
    assert d == ref


def test_plan_typed(cli):
    text = run_cli(cli, "plan", PLAN, "--task", TASK, "--json", "--budget", "40", "--seed", "2", "--top", "3")
    ref = json.loads(text)
    r = gw.plan(PLAN, TASK, budget=40, seed=2, top=3)
    assert isinstance(r, gw.PlanResult)
    assert r.to_json() == text
    assert r.to_dict() == ref
    assert (r.seed, r.budget, r.interrupted, r.complete) == (2, 40, False, True)
    m = len(ref["directions"])
    assert r.directions == [d["name"] for d in ref["directions"]]
    assert is_array(r.wrenches, (m, 6)) and np.array_equal(r.wrenches, [d["wrench"] for d in ref["directions"]])
    assert is_array(r.required, (m,))
    best, rb = r.best, ref["best"]
    assert isinstance(best, gw.Candidate)
    assert best.score == rb["score"] == r.score
    assert best.squeeze_lambda == rb["lambda"] == r.squeeze_lambda
    assert best.index == rb["index"] and best.phase == rb["phase"] and best.worst == rb["worst"]
    assert best.to_dict() == rb
    # Per-direction margins: alpha_max / required, and the score is their minimum.
    assert is_array(best.margins, (m,)) and np.array_equal(best.margins, [d["margin"] for d in rb["directions"]])
    assert np.array_equal(r.margins(), best.margins) and np.array_equal(r.alpha_max(), best.alpha_max)
    assert best.score == best.margins.min() == best.margins[best.worst]
    for dm, d in zip(best.directions, rb["directions"]):
        assert isinstance(dm, gw.DirectionMargin)
        assert (dm.name, dm.alpha_max, dm.required, dm.margin, dm.limit) == (
            d["name"],
            d["alpha_max"],
            d["required"],
            d["margin"],
            d["limit"],
        )
        assert dm.binding.to_dict() == d["binding"]
    nq = len(rb["gains"])
    assert is_array(best.kp, (nq,)) and np.array_equal(best.kp, [g["kp"] for g in rb["gains"]])
    assert is_array(best.gain_scale, (nq,)) and best.joints == [g["joint"] for g in rb["gains"]]
    n = len(rb["contacts"])
    assert is_array(best.preload_forces, (n, 3)) and np.array_equal(best.preload_forces, rb["preload_forces"])
    for c, rc in zip(best.contacts, rb["contacts"]):
        assert isinstance(c, gw.Contact)
        assert (c.finger, c.x, c.side) == (rc["finger"], rc["x"], rc["side"])
        assert is_array(c.p_oc, (3,)) and np.array_equal(c.p_oc, rc["p_oc"])
        assert is_array(c.normal_oc, (3,)) and np.isclose(np.linalg.norm(c.normal_oc), 1.0, rtol=0, atol=1e-12)
        assert c.to_dict() == rc
    assert [c.to_dict() for c in r.top] == ref["top"] and len(r.top) == 3
    # Counts: the typed fields are the JSON's, and they add up as documented.
    k, rk = r.counts, ref["counts"]
    assert isinstance(k, gw.Counts) and k.to_dict() == rk
    assert (k.evaluated, k.global_phase, k.refine_phase, k.feasible, k.pruned, k.infeasible) == (
        rk["evaluated"],
        rk["global"],
        rk["refine"],
        rk["feasible"],
        rk["pruned"],
        rk["infeasible"],
    )
    assert k.global_phase + k.refine_phase == k.evaluated == k.feasible + k.pruned + k.infeasible
    br = k.by_reason
    assert isinstance(br, gw.InfeasibleCounts) and br.to_dict() == rk["by_reason"]
    assert sum(getattr(br, name) for name in rk["by_reason"]) == k.infeasible
    assert r.infeasible_examples == [(e["reason"], e["index"], e["message"]) for e in ref["infeasible_examples"]]
    assert r.no_feasible is None
    assert json.loads(json.dumps(r.to_dict())) == ref
    assert repr(r).startswith(f"PlanResult(score={r.score!r}")


def test_hand_arrays(root):
    h = gw.load_hand(root / "robots/paper_hand.toml")
    nq = len(h.joints)
    for a in (h.lower, h.upper, h.effort, h.kp, h.mid_configuration()):
        assert is_array(a, (nq,))
    assert np.all(h.lower <= h.mid_configuration()) and np.all(h.mid_configuration() <= h.upper)
    assert np.array_equal(h.mid_configuration(), (h.lower + h.upper) / 2)
    assert "Hand(name=" in repr(h)


def test_job_report_to_dict(tmp_path, root):
    reps = gw.batch([{"name": "j", "scenario": str(root / PLAN), "task": str(root / TASK), "budget": 4}], tmp_path)
    d = reps[0].to_dict()
    assert json.loads(json.dumps(d)) == d and d["status"] == "done" and d["file"] == str(tmp_path / "j.json")


def test_readme_example_runs(root, tmp_path, capsys):
    """The README's Python example (its first python block after "## Python") runs as
    written from the repository root, and does what its comments say."""
    text = (root / "README.md").read_text()
    section = text[text.index("\n## Python\n") :]
    code = section[section.index("```python\n") + len("```python\n") :]
    code = code[: code.index("```")]
    out = tmp_path / "best.json"
    assert 'open("best.json", "w")' in code
    ns = {}
    exec(compile(code.replace('"best.json"', repr(str(out))), "README.md", "exec"), ns)
    plan, r = ns["plan"], ns["r"]
    assert out.read_text() == plan.to_json()
    assert plan.best.score == plan.best.margins.min() > 0
    assert ns["pre"].f_c.shape == (3, 3) and r.mode == "linear"
    assert "19.39" in capsys.readouterr().out  # alpha_max along (-s, 0, -s), as commented


def test_stubs_match_the_classes(root):
    """The type stubs (what editors complete) list exactly the public attributes and
    methods of each class and the package's public names."""
    import ast

    tree = ast.parse((root / "python/graspwell/__init__.pyi").read_text())
    stubbed = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            stubbed[node.name] = {
                n.target.id if isinstance(n, ast.AnnAssign) else n.name
                for n in node.body
                if isinstance(n, (ast.FunctionDef, ast.AnnAssign))
            }
    top = set(stubbed)
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
        elif isinstance(node, ast.ImportFrom):
            top |= {a.asname or a.name for a in node.names}
    assert set(gw.__all__) <= top, set(gw.__all__) - top
    for name, members in stubbed.items():
        cls = getattr(gw, name)
        public = {m for m in dir(cls) if not m.startswith("_")}
        if name == "JobReport":
            public |= {f for f in cls.__dataclass_fields__}
        assert members == public, (name, members ^ public)
