"""A batch of grasp plans on a Ray cluster: one Ray task per job, results gathered by the
driver, failures reported per job, tasks retried when a worker dies.

    python python/examples/ray_batch.py examples/batch/jobs.jsonl --out results/ [--address auto]

Each task plans one job with graspwell.plan (the GIL is released while it computes) and
returns the text of its result file (the format of `graspwell plan --out`); the driver
writes OUT/NAME.json atomically as each task finishes. So:

- nothing is lost when a worker dies: Ray reruns the task (`max_retries`, for system
  failures such as a killed worker process or a lost node), and plans are deterministic
  (same inputs and seed, same result on any worker and thread count), so the rerun's
  result is the one the first run would have given;
- a job whose inputs are bad fails alone: its exception (a graspwell.errors
  InputError, with file and field) is caught in the task and reported, not retried (a
  rerun would fail the same way);
- a rerun of the driver skips the jobs whose result file exists (resume), as
  `graspwell batch` does.

On a multi-machine cluster: start Ray on each machine (`ray start --head` on one, `ray
start --address=HEAD:6379` on the others), install the package on every node (`pip
install ./python`), and run this driver with `--address auto` on the head. The workers
read the scenario, task and hand files: run from a checkout present at the same path on
every node, or pass `--ship` to send the working directory with the tasks (Ray's
runtime_env working_dir; then give paths relative to it). Results come back to the
driver, so only the driver's machine needs the output folder.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional

import ray

import graspwell as gw


@ray.remote(num_cpus=1)
def plan_task(job: Dict[str, Any], threads: int = 1, started: Optional[str] = None) -> Dict[str, Any]:
    """Plan one job; the result file's text, or the error (bad input fails alone).
    `started`: a folder where the task leaves `NAME.PID` as it starts (tests use it to
    find and kill the worker mid-batch)."""
    if started:
        Path(started, f"{job['name']}.{os.getpid()}").touch()
    t0 = time.monotonic()
    try:
        r = gw.plan(job["scenario"], job["task"], budget=job.get("budget"), seed=job.get("seed"), threads=threads, top=job.get("top"))
    except gw.GraspwellError as e:
        return {"name": job["name"], "status": "failed", "error": str(e)}
    return {
        "name": job["name"],
        "status": "done" if r.best is not None else "no_feasible",
        "score": r.score,
        "seconds": time.monotonic() - t0,
        "text": r.out_file_json(),
        "pid": os.getpid(),
    }


def run_batch(
    jobs: Any,
    out: os.PathLike | str,
    threads: int = 1,
    max_retries: int = 3,
    started: Optional[str] = None,
    log=print,
) -> List[gw.JobReport]:
    """Run `jobs` (as graspwell.read_jobs takes them) on the Ray cluster this process is
    connected to (ray.init first); one report per job, in the jobs' order."""
    js = gw.read_jobs(jobs)
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    reports: Dict[str, gw.JobReport] = {}
    pending = {}
    for j in js:
        file = out_dir / f"{j['name']}.json"
        if file.exists():
            reports[j["name"]] = gw.JobReport(j["name"], "skipped", file=file)
            continue
        # Plain data to the task: paths as strings.
        job = {k: (str(v) if isinstance(v, Path) else v) for k, v in j.items()}
        ref = plan_task.options(max_retries=max_retries, retry_exceptions=False).remote(job, threads, started)
        pending[ref] = j["name"]
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        ref = done[0]
        name = pending.pop(ref)
        try:
            r = ray.get(ref)
        except ray.exceptions.RayError as e:
            # Retries spent (the worker died every time) or the task itself broke.
            reports[name] = gw.JobReport(name, "failed", error=f"{type(e).__name__}: {e}")
            log(f"{name}: failed: {e}")
            continue
        if r["status"] == "failed":
            reports[name] = gw.JobReport(name, "failed", error=r["error"])
            log(f"{name}: failed: {r['error']}")
            continue
        file = out_dir / f"{name}.json"
        gw._write_atomic(file, r["text"])
        reports[name] = gw.JobReport(name, r["status"], file=file, score=r["score"], seconds=r["seconds"])
        log(f"{name}: {r['status']} (best margin {r['score']}, {r['seconds']:.1f} s)")
    return [reports[j["name"]] for j in js]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("jobs", help="JSON Lines file or directory of NAME.toml / NAME.task.toml pairs")
    ap.add_argument("--out", required=True, help="folder of the result files NAME.json")
    ap.add_argument("--address", default=None, help="Ray cluster address ('auto' for the running cluster; default: a local one)")
    ap.add_argument("--threads", type=int, default=1, help="planner threads per task (one CPU per task is reserved)")
    ap.add_argument("--retries", type=int, default=3, help="reruns of a task whose worker died")
    ap.add_argument("--ship", action="store_true", help="send the working directory to the workers (runtime_env)")
    a = ap.parse_args()
    ray.init(address=a.address, runtime_env={"working_dir": "."} if a.ship else None)
    reports = run_batch(a.jobs, a.out, threads=a.threads, max_retries=a.retries)
    counts: Dict[str, int] = {}
    for r in reports:
        counts[r.status] = counts.get(r.status, 0) + 1
    print(f"{len(reports)} jobs: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())))
    print([dataclasses.asdict(r) for r in reports if r.status == "failed"] or "no failures")
    return 1 if counts.get("failed") else 0


if __name__ == "__main__":
    sys.exit(main())
