"""Throughput of a batch of plans (jobs per second): 1 process, 2 processes, and a local
2-CPU Ray cluster (python/examples/ray_batch.py), each plan on one thread.

    python python/bench/batch_throughput.py [--jobs 100] [--budget 200]

The jobs are the bundled paper plan (examples/paper_plan.toml against
examples/paper_task.toml) with seeds 1..N and the budget of examples/batch/jobs.jsonl.
Results go to a temporary folder; each configuration starts from an empty one.
"""

import argparse
import multiprocessing as mp
import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")  # Ray on loopback

import graspwell as gw  # noqa: E402


def jobs(n, budget):
    sc = str(ROOT / "examples/paper_plan.toml")
    task = str(ROOT / "examples/paper_task.toml")
    return [{"name": f"j{k}", "scenario": sc, "task": task, "budget": budget, "seed": k + 1} for k in range(n)]


def half(args):
    js, out = args
    return gw.batch(js, out, threads=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=100)
    ap.add_argument("--budget", type=int, default=200)
    a = ap.parse_args()
    js = jobs(a.jobs, a.budget)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        gw.batch(js, Path(tmp, "one"), threads=1)
        t1 = time.perf_counter()
        print(f"1 process:   {a.jobs / (t1 - t0):6.1f} jobs/s ({t1 - t0:.1f} s)")
        out2 = Path(tmp, "two")
        with mp.get_context("spawn").Pool(2) as pool:
            t0 = time.perf_counter()
            pool.map(half, [(js[0::2], out2), (js[1::2], out2)])
            t1 = time.perf_counter()
        print(f"2 processes: {a.jobs / (t1 - t0):6.1f} jobs/s ({t1 - t0:.1f} s)")
        import importlib.util

        import ray

        spec = importlib.util.spec_from_file_location("ray_batch", ROOT / "python/examples/ray_batch.py")
        rb = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(rb)
        ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
        try:
            # Warm the two workers (process start, import) outside the timing.
            ray.get([rb.plan_task.remote(dict(js[0], name="warm", budget=1)) for _ in range(2)])
            t0 = time.perf_counter()
            rb.run_batch(js, Path(tmp, "ray"), threads=1, log=lambda *_: None)
            t1 = time.perf_counter()
        finally:
            ray.shutdown()
        print(f"Ray, 2 CPUs: {a.jobs / (t1 - t0):6.1f} jobs/s ({t1 - t0:.1f} s)")
        for name in ("two", "ray"):
            for j in js:
                assert Path(tmp, name, j["name"] + ".json").read_text() == Path(tmp, "one", j["name"] + ".json").read_text()
        print("every result equal across the three")


if __name__ == "__main__":
    main()
