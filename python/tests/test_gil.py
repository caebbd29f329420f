"""Long calls release the GIL and honour Ctrl-C (issue 13).

GIL: a Python thread counts while a plan (or a loop of alpha_max_all calls) runs in the
main thread; it sleeps for zero seconds after each increment, which gives the GIL
away. The switch interval is made huge for these tests (sys.setswitchinterval), so
the interpreter never takes the GIL from a thread that holds it: the counting thread
can run only while the other one has released the GIL itself. If the plan held the
GIL while it computes (apart from its progress callback, a list append, which releases
nothing), the counter could not move at all between the first and the last callback;
it must move many times there.

Ctrl-C: `_thread.interrupt_main()` from another thread (what SIGINT does) and a
KeyboardInterrupt raised by the progress callback each stop a long plan at the next
batch of candidates (the exception's `graspwell_progress` says how far it got);
afterwards the same scenario plans again and gives the same result as before, so the
interpreter and the package are usable."""

import _thread
import sys
import threading
import time

import pytest

import graspwell as gw

from conftest import ROOT

SC = str(ROOT / "examples/paper_plan.toml")
TASK = str(ROOT / "examples/paper_task.toml")
TABLE = str(ROOT / "examples/paper_table1.toml")


@pytest.fixture
def no_forced_switch():
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        yield
    finally:
        sys.setswitchinterval(old)


class Counter:
    """A thread that increments `n` and gives the GIL away after each increment."""

    def __init__(self):
        self.n = 0
        self._stop = False
        self._t = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop:
            self.n += 1
            time.sleep(0)

    def __enter__(self):
        self._t.start()
        return self

    def __exit__(self, *exc):
        self._stop = True
        self._t.join()


def test_plan_releases_the_gil(no_forced_switch):
    samples = []
    with Counter() as c:
        r = gw.plan(SC, TASK, budget=600, seed=4, threads=1, progress=lambda d, t, b: samples.append(c.n))
    assert len(samples) >= 2, samples
    during = samples[-1] - samples[0]
    # With the GIL held it would be 0 (see the module doc).
    assert during >= 100, (during, len(samples))
    # And the result is the plan's, whatever ran beside it.
    assert r.to_json() == gw.plan(SC, TASK, budget=600, seed=4, threads=1).to_json()


def test_alpha_max_all_releases_the_gil(no_forced_switch):
    """The Rust loop over directions: the counter moves while it runs (it could not,
    were the GIL held through the calls)."""
    sc = gw.Scenario.from_file(TABLE)
    sc.preload()
    with Counter() as c:
        before = c.n
        for _ in range(100):
            sc.alpha_max_all()
        during = c.n - before
    assert during >= 100, during


def _batch_size(sc):
    """Candidates in the planner's first batch: the `done` of its first report."""
    first = []

    def cb(done, total, best):
        first.append(done)
        raise StopIteration

    with pytest.raises(StopIteration) as e:
        gw.plan(sc, TASK, budget=20_000, seed=1, threads=1, progress=cb)
    assert e.value.graspwell_progress == (first[0], 20_000)
    return first[0]


@pytest.mark.parametrize("progress", [None, slice], ids=["no callback", "C callback"])
def test_interrupt_main_stops_plan_promptly_and_interpreter_stays_usable(
    no_forced_switch, sigint_default, progress
):
    """Ctrl-C (simulated by _thread.interrupt_main from another thread) while the plan
    computes, with no Python code of the caller's to notice it: no callback, or a
    callback in C (`slice`, which runs no signal handlers). The plan's own check after
    each batch must raise it. The sending thread waits for a flag the main thread sets
    just before calling plan on a loaded scenario, and with forced switches off it can
    see the flag only once plan has released the GIL: the interrupt arrives while the
    plan runs."""
    sc = gw.Scenario.from_file(SC)
    batch = _batch_size(sc)
    before = gw.plan(sc, TASK, budget=30, seed=9, threads=1)
    go = []

    def send():
        while not go:
            time.sleep(0)
        _thread.interrupt_main()

    w = threading.Thread(target=send)
    w.start()
    with pytest.raises(KeyboardInterrupt) as e:
        go.append(True)
        gw.plan(sc, TASK, budget=20_000, seed=1, threads=1, progress=progress)
    w.join()
    # Stopped by the check after a batch, not at the end of the search (a signal seen
    # only when plan returns carries no progress): promptly, within the first few
    # batches (the first unless the sending thread waited that long for the GIL).
    done, total = e.value.graspwell_progress
    assert total == 20_000
    assert 1 <= done <= 10 * batch, (done, batch)
    # Usable: the same plan again gives the same result as before.
    assert gw.plan(sc, TASK, budget=30, seed=9, threads=1).to_json() == before.to_json()


def test_keyboard_interrupt_from_callback_stops_plan():
    calls = []

    def cb(done, total, best):
        calls.append(done)
        if len(calls) == 2:
            raise KeyboardInterrupt

    sc = gw.Scenario.from_file(SC)
    with pytest.raises(KeyboardInterrupt) as e:
        gw.plan(sc, TASK, budget=20_000, seed=1, threads=2, progress=cb)
    assert len(calls) == 2
    assert e.value.graspwell_progress == (calls[-1], 20_000)
    # The scenario object is still good: a short plan on it equals one on a fresh load.
    assert gw.plan(sc, TASK, budget=20, seed=3).to_json() == gw.plan(SC, TASK, budget=20, seed=3).to_json()


def test_interrupt_main_stops_alpha_max_all_between_directions(no_forced_switch, sigint_default):
    """Ctrl-C during a long alpha_max_all (the paper scenario with its six directions
    repeated 50 times, from Python data) stops it between two directions: the exception
    says how many were done, fewer than all (a signal seen only when the call returned
    would carry no progress). Sent as in the plan test above, once the call has
    released the GIL."""
    import tomllib

    with open(TABLE, "rb") as f:
        data = tomllib.load(f)
    data["direction"] = [dict(d, name=f"{d['name']} #{k}") for k in range(50) for d in data["direction"]]
    sc = gw.Scenario.from_dict(data, path=TABLE)
    sc.preload()
    n = len(sc.directions)
    go = []

    def send():
        while not go:
            time.sleep(0)
        _thread.interrupt_main()

    w = threading.Thread(target=send)
    w.start()
    with pytest.raises(KeyboardInterrupt) as e:
        go.append(True)
        sc.alpha_max_all()
    w.join()
    done, total = e.value.graspwell_progress
    assert total == n == 300
    assert 1 <= done < n
    # Usable: the directions done again equal those of a fresh call.
    assert sc.alpha_max(0).alpha_max == sc.alpha_max_all()[0].alpha_max
