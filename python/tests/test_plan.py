"""The planner from Python: progress callback, determinism across thread counts,
Ctrl-C, batch and its resume."""

import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import graspwell as gw

from conftest import ROOT, SIGINT_DEFAULT, run_cli

SC = str(ROOT / "examples/paper_plan.toml")
TASK = str(ROOT / "examples/paper_task.toml")


def test_progress_is_called():
    calls = []
    r = gw.plan(SC, TASK, budget=40, seed=2, progress=lambda d, t, b: calls.append((d, t, b)))
    assert calls, "progress was never called"
    done = [c[0] for c in calls]
    assert done == sorted(done)
    assert all(t == 40 for _, t, _ in calls)
    assert done[-1] == r.counts.evaluated
    # The best score reported last is the result's.
    assert calls[-1][2] == r.score


def test_progress_exception_stops_and_propagates():
    class Stop(Exception):
        pass

    seen = []

    def cb(done, total, best):
        seen.append(done)
        raise Stop("enough")

    with pytest.raises(Stop):
        gw.plan(SC, TASK, budget=5000, seed=1, progress=cb)
    assert len(seen) == 1


def test_plan_deterministic_across_threads():
    a = gw.plan(SC, TASK, budget=64, seed=5, threads=1)
    b = gw.plan(SC, TASK, budget=64, seed=5, threads=2)
    c = gw.plan(SC, TASK, budget=64, seed=5, threads=3)
    assert a.to_json() == b.to_json() == c.to_json()
    assert a.best is not None


def test_ctrl_c_interrupts_plan():
    """SIGINT during a long plan raises KeyboardInterrupt promptly (the search stops at
    the next batch through the cancel flag)."""
    code = textwrap.dedent(
        f"""
        {SIGINT_DEFAULT}
        import sys, graspwell as gw
        def cb(done, total, best):
            if done and not getattr(cb, "said", False):
                cb.said = True
                print("started", flush=True)
        try:
            gw.plan({SC!r}, {TASK!r}, budget=1_000_000, seed=1, threads=1, progress=cb)
            print("finished", flush=True)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
        """
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert out.strip() == "interrupted"
    assert p.returncode == 0


def _jobs(tmp_path):
    lines = [
        {"name": "a", "scenario": SC, "task": TASK, "budget": 24, "seed": 1},
        {"name": "b", "scenario": SC, "task": TASK, "budget": 24, "seed": 2},
    ]
    f = tmp_path / "jobs.jsonl"
    f.write_text("# two jobs\n" + "\n".join(json.dumps(l) for l in lines) + "\n")
    return f


def test_batch_equals_cli_and_resumes(cli, tmp_path):
    jobs = _jobs(tmp_path)
    out_py = tmp_path / "py"
    out_cli = tmp_path / "cli"
    reports = gw.batch(jobs, out_py)
    assert [r.status for r in reports] == ["done", "done"]
    run_cli(cli, "batch", str(jobs), "--out", str(out_cli))
    for n in ("a", "b"):
        assert (out_py / f"{n}.json").read_text() == (out_cli / f"{n}.json").read_text()
    # Resume: a rerun skips what exists and runs what is missing.
    (out_py / "b.json").unlink()
    again = gw.batch(jobs, out_py)
    assert [r.status for r in again] == ["skipped", "done"]
    assert (out_py / "b.json").read_text() == (out_cli / "b.json").read_text()
    assert not [p for p in out_py.iterdir() if p.name.startswith(".")], "temporary file left"


def test_batch_failing_job_reported(tmp_path):
    jobs = [
        {"name": "good", "scenario": SC, "task": TASK, "budget": 8},
        {"name": "bad", "scenario": str(tmp_path / "missing.toml"), "task": TASK},
    ]
    reports = gw.batch(jobs, tmp_path / "out")
    assert [r.status for r in reports] == ["done", "failed"]
    assert "missing.toml" in reports[1].error


def test_malformed_jobs_file_names_line(tmp_path):
    f = tmp_path / "jobs.jsonl"
    f.write_text('{"scenario": "a.toml", "task": "b.toml"}\n\n{"scenario": "a.toml", "task": 3}\n')
    with pytest.raises(gw.InputError) as e:
        gw.batch(f, tmp_path / "out")
    assert f"{f}:3" in str(e.value)
    f.write_text("not json\n")
    with pytest.raises(gw.InputError) as e:
        gw.batch(f, tmp_path / "out")
    assert "line 1" in str(e.value) and e.value.file == str(f)


def test_batch_defaults_equal_cli_options(cli, tmp_path):
    """budget/seed for jobs that set none, as `graspwell batch --budget --seed` does."""
    f = tmp_path / "jobs.jsonl"
    f.write_text(json.dumps({"name": "d", "scenario": SC, "task": TASK}) + "\n")
    gw.batch(f, tmp_path / "py", budget=12, seed=7)
    run_cli(cli, "batch", str(f), "--out", str(tmp_path / "cli"), "--budget", "12", "--seed", "7")
    assert (tmp_path / "py/d.json").read_text() == (tmp_path / "cli/d.json").read_text()
