"""The Ray recipe (python/examples/ray_batch.py) on a real local Ray cluster: a head node
and its worker processes on loopback, a batch of
plans as Ray tasks, one worker process killed (SIGKILL) while it plans; every job's
result must be present and equal, text for text, to the single-process result."""

import importlib.util
import json
import os
import signal
import time
from pathlib import Path

import pytest

import graspwell as gw

from conftest import ROOT

# Keep the cluster on loopback: with this off, Ray binds and advertises 127.0.0.1 (not
# the machine's other addresses), as it does on macOS and Windows. Read at import.
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"

ray = pytest.importorskip("ray", reason="ray is not installed here (pip install ray); the Ray recipe is not tested")

SC = str(ROOT / "examples/paper_plan.toml")
TASK = str(ROOT / "examples/paper_task.toml")


def _recipe():
    spec = importlib.util.spec_from_file_location("ray_batch", ROOT / "python/examples/ray_batch.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


@pytest.fixture(scope="module")
def cluster():
    """A local Ray cluster on loopback: the head node (GCS, raylet) and its worker
    processes, two CPUs, so two tasks plan at once."""
    ray.init(address="local", num_cpus=2, _node_ip_address="127.0.0.1", include_dashboard=False, log_to_driver=False)
    try:
        yield
    finally:
        ray.shutdown()


def test_batch_survives_a_killed_worker(cluster, tmp_path):
    assert [n["NodeManagerAddress"] for n in ray.nodes() if n["Alive"]] == ["127.0.0.1"]
    rb = _recipe()
    # Six jobs; budgets large enough (about a second each) to kill one mid-plan.
    jobs = [
        {"name": f"job{k}", "scenario": SC, "task": TASK, "budget": 3000, "seed": k + 1}
        for k in range(6)
    ]
    jobs.append({"name": "bad", "scenario": str(tmp_path / "missing.toml"), "task": TASK})
    started = tmp_path / "started"
    started.mkdir()
    out = tmp_path / "out"

    import threading

    killed = {}

    def killer():
        # The first task to start: kill its worker process while it plans.
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            marks = sorted(started.iterdir())
            if marks:
                name, pid = marks[0].name.rsplit(".", 1)
                time.sleep(0.2)
                os.kill(int(pid), signal.SIGKILL)
                killed[name] = int(pid)
                return
            time.sleep(0.02)

    t = threading.Thread(target=killer)
    t.start()
    reports = rb.run_batch(jobs, out, threads=1, max_retries=3, started=str(started), log=lambda *_: None)
    t.join()
    assert killed, "no task started"
    # The killed task ran again: some job started twice, in two processes (it is the
    # first job to start unless that one finished within the 0.2 s before the kill and
    # its worker took the next).
    starts = {}
    for p in started.iterdir():
        job, pid = p.name.rsplit(".", 1)
        starts.setdefault(job, set()).add(pid)
    rerun = [j for j, pids in starts.items() if len(pids) >= 2]
    assert rerun, f"no task was retried after killing {killed}: {starts}"
    assert str(next(iter(killed.values()))) in starts[rerun[0]]

    by = {r.name: r for r in reports}
    assert by["bad"].status == "failed" and "missing.toml" in by["bad"].error
    for j in jobs[:-1]:
        r = by[j["name"]]
        assert r.status == "done", r
        single = gw.plan(SC, TASK, budget=j["budget"], seed=j["seed"], threads=1)
        assert (out / f"{j['name']}.json").read_text() == single.out_file_json()
    assert not (out / "bad.json").exists()

    # Resume: a rerun skips every finished job.
    again = rb.run_batch(jobs[:-1], out, log=lambda *_: None)
    assert [r.status for r in again] == ["skipped"] * 6
