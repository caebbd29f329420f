"""Bad input: library errors as graspwell.errors exceptions with the file and field;
wrong Python types, shapes and dtypes as TypeError/ValueError naming the argument."""

import subprocess
import sys
import textwrap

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


# --- every public function: a wrong type, a wrong shape, a wrong dtype and a NaN -------
#
# Each case is (call, exception, text the message must contain: the argument's name).
# "Shape" and "dtype" for an integer or path argument mean a NumPy array or a NumPy
# float where a plain int or path is wanted.

NAN = float("nan")
PLAN = ROOT / "examples/paper_plan.toml"
URDF = ROOT / "robots/paper_hand.urdf"


def _table_data(**object_changes):
    import tomllib

    with open(TABLE, "rb") as f:
        data = tomllib.load(f)
    data["object"].update(object_changes)
    return data


def _job(**kw):
    return dict({"scenario": str(PLAN), "task": str(TASK), "budget": 4}, **kw)


CASES = {
    # load_hand(path, tips)
    "load_hand path type": (lambda sc: gw.load_hand(3), TypeError, "path"),
    "load_hand tips type": (lambda sc: gw.load_hand(URDF, tips=5), TypeError, "tips"),
    "load_hand tips shape": (lambda sc: gw.load_hand(URDF, tips=[("f1_distal", [0.0, 0.0])]), ValueError, "tips[0][1]"),
    "load_hand tips dtype": (lambda sc: gw.load_hand(URDF, tips=[("f1_distal", np.array(["a", "b", "c"]))]), TypeError, "tips[0][1]"),
    "load_hand tips nan": (lambda sc: gw.load_hand(URDF, tips=[("f1_distal", [0.0, NAN, 0.0])]), ValueError, "tips[0][1]"),
    # Scenario.from_file(path)
    "from_file type": (lambda sc: gw.Scenario.from_file(3), TypeError, "path"),
    "from_file shape": (lambda sc: gw.Scenario.from_file(np.array([str(TABLE)])), TypeError, "path"),
    "from_file dtype": (lambda sc: gw.Scenario.from_file(np.float64(1.0)), TypeError, "path"),
    "from_file nan": (lambda sc: gw.Scenario.from_file(NAN), TypeError, "path"),
    # Scenario.from_toml(text, path)
    "from_toml text type": (lambda sc: gw.Scenario.from_toml(b"hand = 1"), TypeError, "text"),
    "from_toml text shape": (lambda sc: gw.Scenario.from_toml(["hand = 1"]), TypeError, "text"),
    "from_toml path dtype": (lambda sc: gw.Scenario.from_toml("", path=np.int64(3)), TypeError, "path"),
    "from_toml nan": (lambda sc: gw.Scenario.from_toml(NAN), TypeError, "text"),
    # Scenario.from_dict(data, path)
    "from_dict type": (lambda sc: gw.Scenario.from_dict([1, 2]), TypeError, "data"),
    "from_dict shape": (lambda sc: gw.Scenario.from_dict(_table_data(position=[0.0, 0.1]), path=TABLE), gw.InputError, "position"),
    "from_dict dtype": (lambda sc: gw.Scenario.from_dict(_table_data(position=np.array([0, 1j, 0])), path=TABLE), TypeError, "object.position"),
    "from_dict nan": (lambda sc: gw.Scenario.from_dict(_table_data(position=np.array([0.0, NAN, 0.09])), path=TABLE), ValueError, "object.position[1]"),
    "from_dict nan scalar": (lambda sc: gw.Scenario.from_dict(_table_data(length=np.float64(NAN)), path=TABLE), ValueError, "object.length"),
    # Scenario.preload(variant)
    "preload type": (lambda sc: sc.preload("0"), TypeError, "variant"),
    "preload shape": (lambda sc: sc.preload(np.array([0])), TypeError, "variant"),
    "preload dtype": (lambda sc: sc.preload(np.float64(0.0)), TypeError, "variant"),
    "preload nan": (lambda sc: sc.preload(NAN), TypeError, "variant"),
    # Scenario.alpha_max(direction, linear, variant)
    "alpha_max direction type": (lambda sc: sc.alpha_max("up"), TypeError, "direction"),
    "alpha_max direction shape": (lambda sc: sc.alpha_max(np.zeros((3, 1))), ValueError, "direction"),
    "alpha_max direction dtype": (lambda sc: sc.alpha_max(np.array([1, 0, 0], dtype=complex)), TypeError, "direction"),
    "alpha_max direction nan": (lambda sc: sc.alpha_max([0.0, NAN, -1.0]), ValueError, "direction"),
    "alpha_max direction inf": (lambda sc: sc.alpha_max(np.array([0.0, 0.0, -np.inf])), ValueError, "direction"),
    "alpha_max linear type": (lambda sc: sc.alpha_max(0, linear="yes"), TypeError, "linear"),
    "alpha_max linear shape": (lambda sc: sc.alpha_max(0, linear=np.array([True])), TypeError, "linear"),
    "alpha_max variant dtype": (lambda sc: sc.alpha_max(0, variant=np.float32(1)), TypeError, "variant"),
    "alpha_max variant nan": (lambda sc: sc.alpha_max(0, variant=NAN), TypeError, "variant"),
    # Scenario.alpha_max_all(linear, variant)
    "alpha_max_all linear type": (lambda sc: sc.alpha_max_all(linear=1), TypeError, "linear"),
    "alpha_max_all variant shape": (lambda sc: sc.alpha_max_all(variant=[0]), TypeError, "variant"),
    "alpha_max_all variant dtype": (lambda sc: sc.alpha_max_all(variant=np.float64(0)), TypeError, "variant"),
    "alpha_max_all variant nan": (lambda sc: sc.alpha_max_all(variant=NAN), TypeError, "variant"),
    # Scenario.evaluate(linear)
    "evaluate linear type": (lambda sc: sc.evaluate(linear="no"), TypeError, "linear"),
    "evaluate linear shape": (lambda sc: sc.evaluate(linear=np.array([False, True])), TypeError, "linear"),
    "evaluate linear dtype": (lambda sc: sc.evaluate(linear=np.float64(0.0)), TypeError, "linear"),
    "evaluate linear nan": (lambda sc: sc.evaluate(linear=NAN), TypeError, "linear"),
    # optimize_squeeze(scenario, task)
    "optimize_squeeze scenario type": (lambda sc: gw.optimize_squeeze(3, TASK), TypeError, "scenario"),
    "optimize_squeeze task shape": (lambda sc: gw.optimize_squeeze(sc, [str(TASK)]), TypeError, "task"),
    "optimize_squeeze task dtype": (lambda sc: gw.optimize_squeeze(sc, np.float64(1.0)), TypeError, "task"),
    "optimize_squeeze task nan": (lambda sc: gw.optimize_squeeze(sc, NAN), TypeError, "task"),
    # plan(scenario, task, budget, seed, threads, top, progress)
    "plan scenario type": (lambda sc: gw.plan(3, TASK), TypeError, "scenario"),
    "plan task type": (lambda sc: gw.plan(PLAN, None), TypeError, "task"),
    "plan budget type": (lambda sc: gw.plan(PLAN, TASK, budget="10"), TypeError, "budget"),
    "plan budget shape": (lambda sc: gw.plan(PLAN, TASK, budget=np.array([10])), TypeError, "budget"),
    "plan budget dtype": (lambda sc: gw.plan(PLAN, TASK, budget=np.float64(10.0)), TypeError, "budget"),
    "plan budget nan": (lambda sc: gw.plan(PLAN, TASK, budget=NAN), TypeError, "budget"),
    "plan seed dtype": (lambda sc: gw.plan(PLAN, TASK, seed=1.0), TypeError, "seed"),
    "plan seed too large": (lambda sc: gw.plan(PLAN, TASK, seed=2**64), ValueError, "seed"),
    "plan threads shape": (lambda sc: gw.plan(PLAN, TASK, threads=[2]), TypeError, "threads"),
    "plan top nan": (lambda sc: gw.plan(PLAN, TASK, top=NAN), TypeError, "top"),
    "plan progress type": (lambda sc: gw.plan(PLAN, TASK, progress="print"), TypeError, "progress"),
    # read_jobs(jobs)
    "read_jobs type": (lambda sc: gw.read_jobs(3), TypeError, "jobs"),
    "read_jobs shape": (lambda sc: gw.read_jobs([]), ValueError, "jobs"),
    "read_jobs dtype": (lambda sc: gw.read_jobs([1]), gw.InputError, "jobs[0]"),
    "read_jobs nan": (lambda sc: gw.read_jobs([_job(budget=NAN)]), gw.InputError, "budget"),
    # run_job(job, out, threads, budget, seed, top)
    "run_job job type": (lambda sc: gw.run_job(3, "out"), TypeError, "job"),
    "run_job out type": (lambda sc: gw.run_job(_job(), None), TypeError, "out"),
    "run_job job nan": (lambda sc: gw.run_job(_job(budget=NAN), "out"), gw.InputError, "budget"),
    "run_job budget dtype": (lambda sc: gw.run_job(_job(budget=None), "out", budget=np.float64(4)), TypeError, "budget"),
    # batch(jobs, out, threads, budget, seed, top)
    "batch jobs type": (lambda sc: gw.batch({"scenario": str(PLAN)}, "out"), TypeError, "jobs"),
    "batch out type": (lambda sc: gw.batch([_job()], 3), TypeError, "out"),
    "batch threads shape": (lambda sc: gw.batch([_job()], "out", threads=np.array([1])), TypeError, "threads"),
    "batch budget dtype": (lambda sc: gw.batch([_job()], "out", budget=4.0), TypeError, "budget"),
    "batch seed nan": (lambda sc: gw.batch([_job()], "out", seed=NAN), TypeError, "seed"),
}


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_bad_argument_names_it(sc, case, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # run_job and batch would write to ./out
    call, exc, name = CASES[case]
    with pytest.raises(exc) as e:
        call(sc)
    assert name in str(e.value), str(e.value)
    # Nothing was written for a refused call.
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").iterdir())


def test_no_call_crashes_the_interpreter(tmp_path):
    """Every public function and method, called with each of a set of odd values in
    each argument (in a child interpreter, so that a crash would show as its death by a
    signal rather than kill the test run), raises only ordinary exceptions (TypeError,
    ValueError, OSError, graspwell's), never a Rust panic (pyo3's PanicException, a
    BaseException) or anything else."""
    code = textwrap.dedent(
        f"""
        import itertools, os, sys
        import numpy as np
        import graspwell as gw
        os.chdir({str(tmp_path)!r})
        ROOT = {str(ROOT)!r}
        TABLE, TASK, PLAN = ROOT + "/examples/paper_table1.toml", ROOT + "/examples/paper_task.toml", ROOT + "/examples/paper_plan.toml"
        sc = gw.Scenario.from_file(TABLE)
        odd = [None, -1, 2**70, float("nan"), float("inf"), -0.0, "", b"x", [], {{}}, (), object(),
               np.array([]), np.zeros((0, 3)), np.full(3, np.nan), np.array([1, 2, 3], dtype=np.uint8),
               np.array(["a"]), np.bool_(True), 1j, [[1.0], [2.0, 3.0]], [float("nan")] * 6]
        calls = {{
            "load_hand": (gw.load_hand, [ROOT + "/robots/paper_hand.urdf", ["f1_distal"]]),
            "from_file": (gw.Scenario.from_file, [TABLE]),
            "from_toml": (gw.Scenario.from_toml, ["", TABLE]),
            "from_dict": (gw.Scenario.from_dict, [{{}}, TABLE]),
            "preload": (sc.preload, [0]),
            "alpha_max": (sc.alpha_max, [0, None, 0]),
            "alpha_max_all": (sc.alpha_max_all, [None, 0]),
            "evaluate": (sc.evaluate, [False]),
            "optimize_squeeze": (gw.optimize_squeeze, [sc, TASK]),
            "plan": (gw.plan, [PLAN, TASK, 2, 1, 1, 1, None]),
            "read_jobs": (gw.read_jobs, [[{{"scenario": PLAN, "task": TASK}}]]),
            "run_job": (gw.run_job, [{{"scenario": PLAN, "task": TASK, "budget": 2}}, "out"]),
            "batch": (gw.batch, [[{{"scenario": PLAN, "task": TASK, "budget": 2}}], "out2"]),
        }}
        ok = (TypeError, ValueError, OSError, gw.GraspwellError)
        n = 0
        for name, (f, good) in calls.items():
            for i in range(len(good)):
                for v in odd:
                    args = list(good)
                    args[i] = v
                    try:
                        f(*args)
                    except ok:
                        pass
                    except BaseException as e:
                        print(f"{{name}} argument {{i}} = {{v!r}}: {{type(e).__module__}}.{{type(e).__name__}}: {{e}}")
                        sys.exit(1)
                    n += 1
        print("calls", n)
        """
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (p.returncode, p.stdout, p.stderr[-2000:])
    # Every combination was called (13 functions, 28 arguments, 21 odd values each).
    assert p.stdout.split() == ["calls", str(28 * 21)], p.stdout
