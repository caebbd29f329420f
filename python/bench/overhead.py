"""Python call overhead per alpha_max: a Python loop over the scenario's directions (one
`Scenario.alpha_max` call each) against the Rust loop (`Scenario.alpha_max_all`, one call
for all), on the bundled paper scenario, both modes. The preload is computed once before
timing (both paths share the cached preload).

Run (after `pip install ./python`, from the repository root):

    python python/bench/overhead.py [--repeat 20]

Prints, per mode, the median time of one pass over the 6 directions by each path and the
difference per call. Medians of `repeat` passes; the machine's load shows in the spread.
"""

import argparse
import statistics
import time
from pathlib import Path

import graspwell as gw

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--scenario", default=str(ROOT / "examples/paper_table1.toml"))
    a = ap.parse_args()
    sc = gw.Scenario.from_file(a.scenario)
    n = len(sc.directions)
    sc.preload()
    print(f"{a.scenario}: {n} directions, {a.repeat} passes each, median")
    for linear in (False, True):
        py_t, rs_t = [], []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            py = [sc.alpha_max(i, linear=linear) for i in range(n)]
            t1 = time.perf_counter()
            rs = sc.alpha_max_all(linear=linear)
            t2 = time.perf_counter()
            py_t.append(t1 - t0)
            rs_t.append(t2 - t1)
            assert [r.alpha_max for r in py] == [r.alpha_max for r in rs]
        mp, mr = statistics.median(py_t), statistics.median(rs_t)
        mode = "linear" if linear else "continuation"
        print(
            f"{mode:12}: Python loop {mp * 1e3:8.3f} ms, Rust loop {mr * 1e3:8.3f} ms "
            f"({mr / n * 1e6:8.1f} us per alpha_max); overhead {(mp - mr) / n * 1e6:7.1f} us per call "
            f"({(mp - mr) / mr * 100:+.1f} %)"
        )


if __name__ == "__main__":
    main()
