"""graspwell: how hard a compliant multi-fingered grasp can be shaken before it slips or
damages the object, and which grasp holds best (Python bindings of the Rust library).

The formulation is the repository's ``docs/model.md``; "section N" below refers to it.
Units are SI everywhere (m, N, N m, rad, Pa, J). Frames follow the monogram notation:
``x_wo`` is the pose of the object frame O in the world (palm) frame W, ``p_oc`` the
position of contact frame C's origin in O, ``r_wo`` a rotation matrix R_WO.

Entry points::

    hand = graspwell.load_hand("robots/paper_hand.toml")
    sc = graspwell.Scenario.from_file("examples/paper_table1.toml")
    pre = sc.preload()                      # q, set-points q_ref, contact forces f_c
    r = sc.alpha_max(0)                     # alpha_max along the scenario's direction 0
    r = sc.alpha_max([0.0, 0.0, -1.0])      # ... or along a force direction in W
    table = sc.evaluate()                   # the paper's Table 1
    plan = graspwell.plan("examples/paper_plan.toml", "examples/paper_task.toml", budget=500, seed=1)
    plan.best.contacts, plan.best.margins, plan.counts.by_reason   # the best design

Results are typed, frozen classes (:class:`Preload`, :class:`AlphaMaxResult`,
:class:`PlanResult`, ...): vectors and matrices are read-only float64 NumPy arrays,
``to_dict()`` gives plain data with the command line's JSON field names.

Library errors raise :mod:`graspwell.errors` exceptions (``InputError`` is a
``ValueError``) with the file and field at fault; wrong Python types, shapes or dtypes
raise ``TypeError``/``ValueError`` naming the argument. Long calls release the GIL;
``plan``, ``batch`` and ``alpha_max_all`` stop on Ctrl-C.
"""

from __future__ import annotations

import json
import operator
import os
import tempfile
import time
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Union

import numpy as np

from . import _graspwell
from .errors import (
    AnalysisError,
    FileError,
    GraspwellError,
    InputError,
    InternalError,
    OutputError,
)

__all__ = [
    "AlphaMaxResult",
    "AnalysisError",
    "Candidate",
    "Constraint",
    "Contact",
    "Counts",
    "DirectionMargin",
    "FileError",
    "GraspwellError",
    "Hand",
    "InfeasibleCounts",
    "InputError",
    "InternalError",
    "JobReport",
    "LimitState",
    "MAX_THREADS",
    "OutputError",
    "PlanResult",
    "Preload",
    "Scenario",
    "SqueezeResult",
    "Table",
    "batch",
    "load_hand",
    "optimize_squeeze",
    "plan",
    "read_jobs",
    "run_job",
]

PathLike = Union[str, "os.PathLike[str]"]

#: The largest thread count ``plan`` accepts.
MAX_THREADS: int = _graspwell.MAX_THREADS

Hand = _graspwell.Hand


# --- argument checks: each names the argument ------------------------------------------


def _path(value: Any, name: str) -> str:
    if isinstance(value, (str, os.PathLike)):
        p = os.fspath(value)
        if isinstance(p, str):
            return p
    raise TypeError(f"{name} must be a path (str or os.PathLike), not {type(value).__name__}")


def _opt_int(value: Any, name: str, minimum: Optional[int] = None) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer, not bool")
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer, not {type(value).__name__}") from None
    if minimum is not None and v < minimum:
        raise ValueError(f"{name} must be at least {minimum}, not {v}")
    if v > 2**64 - 1:
        raise ValueError(f"{name} is too large ({v})")
    return v


def _opt_bool(value: Any, name: str) -> Optional[bool]:
    if value is None or isinstance(value, (bool, np.bool_)):
        return None if value is None else bool(value)
    raise TypeError(f"{name} must be a bool, not {type(value).__name__}")


def _vector(value: Any, name: str, lengths: Sequence[int]) -> List[float]:
    """A real, finite 1-d vector of one of `lengths`, as a list of floats."""
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a sequence or array of numbers, not {type(value).__name__}")
    try:
        a = np.asarray(value)
    except Exception as e:  # ragged nested sequences and the like
        raise ValueError(f"{name} is not an array of numbers: {e}") from None
    if a.dtype == object or a.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, not dtype {a.dtype}")
    if a.dtype.kind == "b":
        raise TypeError(f"{name} must hold real numbers, not booleans")
    if a.ndim != 1 or a.shape[0] not in lengths:
        want = " or ".join(f"({n},)" for n in lengths)
        raise ValueError(f"{name} must have shape {want}, not {a.shape}")
    a = a.astype(np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {a.tolist()}")
    return a.tolist()


# --- results: the typed classes of the extension module --------------------------------

#: Results are frozen classes of the extension module: attributes (NumPy float64 arrays,
#: read-only, for vectors and matrices), a ``__repr__``, and ``to_dict()`` giving plain
#: Python data with the field names of the command line's ``--json``.
AlphaMaxResult = _graspwell.AlphaMaxResult
Candidate = _graspwell.Candidate
Constraint = _graspwell.Constraint
Contact = _graspwell.Contact
Counts = _graspwell.Counts
DirectionMargin = _graspwell.DirectionMargin
InfeasibleCounts = _graspwell.InfeasibleCounts
LimitState = _graspwell.LimitState
PlanResult = _graspwell.PlanResult
Preload = _graspwell.Preload
SqueezeResult = _graspwell.SqueezeResult
Table = _graspwell.Table


# --- hand and scenario -----------------------------------------------------------------


def load_hand(path: PathLike, tips: Optional[Sequence[Any]] = None) -> Hand:
    """Load a hand: a hand description file (.toml), or a bare URDF with ``tips``.

    ``tips`` lists the fingertip links of a bare URDF, each a link name or a pair
    (link name, pad centre [x, y, z] in the tip link frame, m); each becomes a finger
    named after its link, mounted on the URDF root.
    """
    p = _path(path, "path")
    t = None
    if tips is not None:
        if isinstance(tips, (str, bytes)) or not isinstance(tips, Iterable):
            raise TypeError("tips must be a list of link names or (link, [x, y, z]) pairs")
        t = []
        for i, tip in enumerate(tips):
            if isinstance(tip, str):
                t.append((tip, [0.0, 0.0, 0.0]))
            elif isinstance(tip, (tuple, list)) and len(tip) == 2 and isinstance(tip[0], str):
                t.append((tip[0], _vector(tip[1], f"tips[{i}][1]", (3,))))
            else:
                raise TypeError(f"tips[{i}] must be a link name or a (link, [x, y, z]) pair")
    return _graspwell.load_hand(p, t)


def _plain(x: Any, where: str) -> Any:
    """Python data (dicts, lists, NumPy arrays and scalars) as JSON-able values."""
    if isinstance(x, dict):
        out = {}
        for k, v in x.items():
            if not isinstance(k, str):
                raise TypeError(f"{where}: keys must be str, not {type(k).__name__}")
            out[k] = _plain(v, f"{where}.{k}" if where else k)
        return out
    if isinstance(x, np.ndarray):
        if x.dtype.kind not in "biuf":
            raise TypeError(f"{where}: arrays must hold real numbers, not dtype {x.dtype}")
        # Element by element, so that a NaN or an infinity is named where it is.
        return _plain(x.tolist(), where)
    if isinstance(x, (list, tuple)):
        return [_plain(v, f"{where}[{i}]") for i, v in enumerate(x)]
    if isinstance(x, np.generic):
        if x.dtype.kind not in "biuf":
            raise TypeError(f"{where}: must be a real number, not {x.dtype}")
        return _plain(x.item(), where)
    if isinstance(x, float) and not np.isfinite(x):
        raise ValueError(f"{where}: must be finite, not {x}")
    if x is None:
        raise TypeError(f"{where}: None has no meaning in a scenario (leave the key out)")
    if isinstance(x, (str, bool, int, float)):
        return x
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    raise TypeError(f"{where}: {type(x).__name__} is not a scenario value")


class Scenario:
    """A loaded, validated scenario: hand, object, contacts, gains, squeeze, analysis
    settings, disturbance directions and object variants (the scenario file format of
    the README). Preloads are computed once per variant and kept."""

    __slots__ = ("_s",)

    def __init__(self, inner: Any):
        if not isinstance(inner, _graspwell.Scenario):
            raise TypeError(
                "use Scenario.from_file, Scenario.from_toml or Scenario.from_dict"
            )
        self._s = inner

    @staticmethod
    def from_file(path: PathLike) -> "Scenario":
        """Load and validate a scenario file (.toml)."""
        return Scenario(_graspwell.Scenario.from_file(_path(path, "path")))

    @staticmethod
    def from_toml(text: str, path: PathLike = "scenario.toml") -> "Scenario":
        """Parse scenario TOML text; ``path`` names it in messages and relative paths in
        it (the hand file) resolve against its folder."""
        if not isinstance(text, str):
            raise TypeError(f"text must be str, not {type(text).__name__}")
        return Scenario(_graspwell.Scenario.from_toml(text, _path(path, "path")))

    @staticmethod
    def from_dict(data: Dict[str, Any], path: PathLike = "scenario.toml") -> "Scenario":
        """Build a scenario from Python data with the scenario file's tables and keys
        (``{"hand": ..., "object": {...}, "contact": [{...}, ...], ...}``); vectors and
        matrices may be NumPy arrays. ``path`` names it in messages and relative paths
        (the hand file) resolve against its folder."""
        if not isinstance(data, dict):
            raise TypeError(f"data must be a dict, not {type(data).__name__}")
        text = json.dumps(_plain(data, ""))
        return Scenario(_graspwell.Scenario.from_json(text, _path(path, "path")))

    @property
    def path(self) -> Path:
        """The scenario file."""
        return Path(self._s.path)

    @property
    def directions(self) -> List[str]:
        """Names of the scenario's directions."""
        return self._s.directions

    @property
    def variants(self) -> List[str]:
        """Labels of the object variants (the table's columns)."""
        return self._s.variants

    @property
    def contact_fingers(self) -> List[str]:
        """The finger touching each contact."""
        return self._s.contact_fingers

    @property
    def linear(self) -> bool:
        """Whether the scenario asks for linear mode."""
        return self._s.linear

    @property
    def hand(self) -> Hand:
        """The scenario's hand."""
        return self._s.hand

    def preload(self, variant: int = 0) -> Preload:
        """Place and preload the grasp of object variant ``variant`` (section 4)."""
        return self._s.preload(_opt_int(variant, "variant", 0))

    def alpha_max(
        self,
        direction: Any = 0,
        linear: Optional[bool] = None,
        variant: int = 0,
    ) -> AlphaMaxResult:
        """alpha_max along ``direction`` (section 5): an index into the scenario's
        directions, or a force 3-vector (N per unit alpha) or wrench 6-vector (force;
        moment about O's origin, N m) in W. ``linear``: closed-form linear mode (True),
        the continuation with geometry updates (False), or the scenario's own mode
        (None)."""
        lin = _opt_bool(linear, "linear")
        v = _opt_int(variant, "variant", 0)
        if isinstance(direction, (int, np.integer)) and not isinstance(direction, (bool, np.bool_)):
            return self._s.alpha_max(index=_opt_int(direction, "direction", 0), linear=lin, variant=v)
        return self._s.alpha_max(vector=_vector(direction, "direction", (3, 6)), linear=lin, variant=v)

    def alpha_max_all(self, linear: Optional[bool] = None, variant: int = 0) -> List[AlphaMaxResult]:
        """alpha_max along every direction of the scenario in one call (the Rust loop)."""
        lin = _opt_bool(linear, "linear")
        return self._s.alpha_max_all(linear=lin, variant=_opt_int(variant, "variant", 0))

    def evaluate(self, linear: bool = False) -> Table:
        """The scenario's table: every direction against every object variant (the
        paper's Table 1), by continuation or, with ``linear`` or a linear scenario, in
        linear mode; ``to_json()`` is ``graspwell evaluate --json [--linear]``."""
        if not isinstance(linear, (bool, np.bool_)):
            raise TypeError(f"linear must be a bool, not {type(linear).__name__}")
        return self._s.evaluate(bool(linear))

    def __repr__(self) -> str:
        return f"Scenario({str(self.path)!r})"


def _scenario(value: Any, name: str = "scenario") -> Scenario:
    if isinstance(value, Scenario):
        return value
    return Scenario.from_file(_path(value, name))


def optimize_squeeze(scenario: Union[Scenario, PathLike], task: PathLike) -> SqueezeResult:
    """The optimal internal forces of the scenario's own contacts against a task file
    (section 6, linear mode at the preloaded geometry)."""
    sc = _scenario(scenario)
    return _graspwell.optimize_squeeze(sc._s, _path(task, "task"))


def plan(
    scenario: Union[Scenario, PathLike],
    task: PathLike,
    budget: Optional[int] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    top: Optional[int] = None,
    progress: Optional[Callable[[int, int, Optional[float]], Any]] = None,
) -> PlanResult:
    """Plan a grasp: search the scenario's ``[search]`` space (contacts, gains, squeeze)
    for the best worst-case margin against the task file's directions.

    ``budget``, ``seed``, ``threads`` and ``top`` override the scenario's search table
    as ``graspwell plan --budget/--seed/--threads/--top`` do; the result does not depend
    on ``threads``. ``progress(done, total, best_score_or_None)`` is called after each
    batch of candidates; an exception it raises stops the search and propagates, and
    Ctrl-C raises ``KeyboardInterrupt``.
    """
    sc = _scenario(scenario)
    t = _path(task, "task")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable, not {type(progress).__name__}")
    return _graspwell.plan(
        sc._s,
        t,
        budget=_opt_int(budget, "budget", 1),
        seed=_opt_int(seed, "seed", 0),
        threads=_opt_int(threads, "threads", 1),
        top=_opt_int(top, "top", 1),
        progress=progress,
    )


# --- batch -----------------------------------------------------------------------------


@dataclass(frozen=True)
class JobReport:
    """What became of one batch job."""

    #: The job's name: its result file is ``OUT/NAME.json``.
    name: str
    #: "done", "no_feasible", "skipped" (result there already) or "failed".
    status: str
    #: The result file (done, no_feasible, skipped).
    file: Optional[Path] = None
    #: The best grasp's worst-case margin (done).
    score: Optional[float] = None
    #: Wall time of the plan (s).
    seconds: Optional[float] = None
    #: Why it failed (the library's message).
    error: Optional[str] = None

    def to_dict(self) -> Dict[str, Any]:
        """The report as plain data (the file as a str), for ``json.dumps``."""
        d = dataclasses.asdict(self)
        d["file"] = None if self.file is None else str(self.file)
        return d


_NAME_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-")
_KEYS = {"name", "scenario", "task", "budget", "seed", "top"}


def _name_problem(name: str) -> Optional[str]:
    if not name:
        return "is empty"
    if len(name.encode()) > 200:
        return "is longer than 200 bytes"
    if name.startswith("."):
        return "starts with '.'"
    if not set(name) <= _NAME_CHARS:
        return "may hold only ASCII letters, digits, '.', '_' and '-'"
    return None


def _job(d: Any, where: str, base: Path) -> Dict[str, Any]:
    """One job (a dict of name, scenario, task, budget, seed, top), checked."""
    def bad(msg: str) -> InputError:
        return InputError(f"{where}: {msg}", where.split(":")[0] if ":" in where else None, where)

    if not isinstance(d, dict):
        raise bad("a job must be an object with scenario and task")
    unknown = set(d) - _KEYS
    if unknown:
        raise bad(f"unknown field(s) {sorted(unknown)}: expected {sorted(_KEYS)}")
    for k in ("scenario", "task"):
        if k not in d:
            raise bad(f"missing field `{k}`")
        if not isinstance(d[k], (str, os.PathLike)):
            raise bad(f"{k} must be a path")
    scenario = Path(d["scenario"])
    task = Path(d["task"])
    scenario = scenario if scenario.is_absolute() else base / scenario
    task = task if task.is_absolute() else base / task
    name = d.get("name", f"{Path(d['scenario']).stem}__{Path(d['task']).stem}")
    if not isinstance(name, str):
        raise bad("name must be a string")
    m = _name_problem(name)
    if m:
        raise bad(f"job name '{name}' {m}")
    out = {"name": name, "scenario": scenario, "task": task, "origin": where}
    for k in ("budget", "seed", "top"):
        v = d.get(k)
        if v is not None and (isinstance(v, bool) or not isinstance(v, int) or v < (1 if k != "seed" else 0)):
            raise bad(f"{k} must be an integer{' of at least 1' if k != 'seed' else ''}")
        out[k] = v
    return out


def read_jobs(jobs: Any) -> List[Dict[str, Any]]:
    """The jobs of a JSON Lines file, a directory of NAME.toml / NAME.task.toml pairs,
    or a list of dicts (as ``graspwell batch`` reads them); errors name the line."""
    if isinstance(jobs, (str, os.PathLike)):
        p = Path(jobs)
        if p.is_dir():
            tasks = sorted(x for x in p.iterdir() if x.name.endswith(".task.toml"))
            out = []
            for t in tasks:
                name = t.name[: -len(".task.toml")]
                m = _name_problem(name)
                if m:
                    raise InputError(f"{t}: file name: job name '{name}' {m}", str(t), "file name")
                s = p / f"{name}.toml"
                if not s.is_file():
                    raise InputError(f"{t}: file name: no scenario {s} beside this task", str(t), "file name")
                out.append({"name": name, "scenario": s, "task": t, "budget": None, "seed": None, "top": None, "origin": str(t)})
            if not out:
                raise InputError(f"{p}: jobs: no NAME.task.toml with its NAME.toml in this directory", str(p), "jobs")
        else:
            try:
                text = p.read_text()
            except OSError as e:
                raise FileError(f"{p}: cannot read file: {e}", str(p)) from None
            out = []
            for k, line in enumerate(text.splitlines()):
                t = line.strip()
                if not t or t.startswith("#"):
                    continue
                where = f"{p}:{k + 1}"
                try:
                    d = json.loads(t)
                except json.JSONDecodeError as e:
                    raise InputError(f"{p}: line {k + 1}: {e}", str(p), f"line {k + 1}") from None
                out.append(_job(d, where, p.parent))
            if not out:
                raise InputError(f"{p}: jobs: no jobs (every line is blank or a comment)", str(p), "jobs")
    elif isinstance(jobs, (list, tuple)):
        out = [_job(d, f"jobs[{i}]", Path.cwd()) for i, d in enumerate(jobs)]
        if not out:
            raise ValueError("jobs is empty")
    else:
        raise TypeError(f"jobs must be a path or a list of dicts, not {type(jobs).__name__}")
    seen: Dict[str, str] = {}
    for j in out:
        if j["name"] in seen:
            raise InputError(
                f"{j['origin']}: job name '{j['name']}' is also the name of the job at {seen[j['name']]}: results would overwrite each other",
                None,
                j["origin"],
            )
        seen[j["name"]] = j["origin"]
    return out


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def run_job(
    job: Dict[str, Any],
    out: PathLike,
    threads: Optional[int] = None,
    budget: Optional[int] = None,
    seed: Optional[int] = None,
    top: Optional[int] = None,
) -> JobReport:
    """Plan one job of :func:`read_jobs` and write ``OUT/NAME.json`` atomically (the file
    ``graspwell plan --out`` writes); a job whose result exists is skipped. The job's
    own budget, seed and top win over the arguments, as in ``graspwell batch``."""
    if not isinstance(job, dict):
        raise TypeError(f"job must be a dict (one of read_jobs' or a job line's), not {type(job).__name__}")
    if "origin" not in job:
        job = _job(job, "job", Path.cwd())
    out_dir = Path(_path(out, "out"))
    file = out_dir / f"{job['name']}.json"
    if file.exists():
        return JobReport(job["name"], "skipped", file=file)
    t0 = time.monotonic()
    try:
        r = plan(
            job["scenario"],
            job["task"],
            budget=job.get("budget") if job.get("budget") is not None else budget,
            seed=job.get("seed") if job.get("seed") is not None else seed,
            threads=threads,
            top=job.get("top") if job.get("top") is not None else top,
        )
    except (GraspwellError, OSError) as e:
        if isinstance(e, OutputError):
            raise
        return JobReport(job["name"], "failed", error=str(e))
    _write_atomic(file, r.out_file_json())
    return JobReport(
        job["name"],
        "done" if r.best is not None else "no_feasible",
        file=file,
        score=r.score,
        seconds=time.monotonic() - t0,
    )


def batch(
    jobs: Any,
    out: PathLike,
    threads: Optional[int] = None,
    budget: Optional[int] = None,
    seed: Optional[int] = None,
    top: Optional[int] = None,
) -> List[JobReport]:
    """Run many independent plans, one result file each (``OUT/NAME.json``, the format
    of ``graspwell plan --out``, written atomically), like ``graspwell batch``.

    ``jobs`` is a JSON Lines file (one ``{"scenario", "task", "name"?, "budget"?,
    "seed"?, "top"?}`` per line, paths relative to the file), a directory of NAME.toml /
    NAME.task.toml pairs, or a list of such dicts (paths relative to the working
    directory). A rerun skips jobs whose result exists; a failing job is reported and
    the others run. ``budget``, ``seed`` and ``top`` apply to the jobs that do not set
    their own (``graspwell batch --budget/--seed/--top``). Ctrl-C stops the batch
    (``KeyboardInterrupt``); what is written stays."""
    t = _opt_int(threads, "threads", 1)
    b = _opt_int(budget, "budget", 1)
    sd = _opt_int(seed, "seed", 0)
    tp = _opt_int(top, "top", 1)
    js = read_jobs(jobs)
    out_dir = Path(_path(out, "out"))
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputError(f"out: {out_dir}: exists and is not a directory", str(out_dir), "out")
    out_dir.mkdir(parents=True, exist_ok=True)
    return [run_job(j, out_dir, t, b, sd, tp) for j in js]
