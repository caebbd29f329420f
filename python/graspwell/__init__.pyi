"""Type stubs of graspwell (see graspwell/__init__.py for the documentation). Units SI:
m, N, N m, rad, J; frames W (palm), O (object), C_i (contacts)."""

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from .errors import (
    AnalysisError as AnalysisError,
    FileError as FileError,
    GraspwellError as GraspwellError,
    InputError as InputError,
    InternalError as InternalError,
    OutputError as OutputError,
)

PathLike = Union[str, os.PathLike[str]]
FloatArray = npt.NDArray[np.float64]
VectorLike = Union[Sequence[float], FloatArray]

MAX_THREADS: int

class Hand:
    """A hand model: fingers, joint variables in the order of q, limits, gains."""

    @property
    def name(self) -> str: ...
    @property
    def path(self) -> Path: ...
    @property
    def urdf_path(self) -> Path: ...
    @property
    def fingers(self) -> List[str]: ...
    @property
    def joints(self) -> List[str]: ...
    @property
    def lower(self) -> FloatArray:
        """Lower joint limits (rad or m), shape (n_q,)."""
    @property
    def upper(self) -> FloatArray:
        """Upper joint limits (rad or m), shape (n_q,)."""
    @property
    def effort(self) -> FloatArray:
        """Effort limits (N m or N), shape (n_q,)."""
    @property
    def kp(self) -> FloatArray:
        """Default servo gains (N m/rad, N/m prismatic), shape (n_q,); NaN for a bare URDF."""
    def mid_configuration(self) -> FloatArray: ...

class Constraint:
    """One constraint (docs/model.md section 5): its kind and the contact or joint it
    concerns. Hashable; equal constraints compare equal."""

    @property
    def kind(self) -> str:
        """"contact", "friction", "energy", "stress", "stability", "joint_limit",
        "effort", "uncontrollable" or "cap" (alpha_cap reached)."""
    @property
    def describe(self) -> str: ...
    @property
    def contact(self) -> Optional[int]:
        """Contact index (contact, friction), else None."""
    @property
    def joint(self) -> Optional[int]:
        """Joint variable index (joint limit, effort), else None."""
    def to_dict(self) -> Dict[str, Any]: ...

class LimitState:
    """The deformed state at alpha_max (docs/model.md section 5)."""

    @property
    def f_c(self) -> FloatArray:
        """Contact forces in the contact frames (N), shape (n, 3)."""
    @property
    def m_n(self) -> FloatArray:
        """Each contact's moment about its inward normal (N m), shape (n,): a soft contact's m_n, 0 at a point contact."""
    @property
    def displacement(self) -> FloatArray:
        """Translation of O's origin from the preloaded pose, initial O frame (m), (3,)."""
    @property
    def rotation(self) -> FloatArray:
        """Rotation vector of R_O0O (rad), shape (3,)."""
    @property
    def q(self) -> FloatArray:
        """Joint values (rad or m), shape (n_q,)."""
    @property
    def torques(self) -> FloatArray:
        """Joint torques J^T f (N m or N), shape (n_q,)."""
    @property
    def energy(self) -> float: ...
    @property
    def work(self) -> float: ...
    @property
    def max_residual(self) -> float: ...
    @property
    def max_residual_rel(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

class AlphaMaxResult:
    """One alpha_max evaluation (docs/model.md section 5)."""

    @property
    def alpha_max(self) -> float:
        """The largest alpha with every constraint holding (N per unit force direction)."""
    @property
    def binding(self) -> Constraint: ...
    @property
    def binding_label(self) -> str:
        """The binding constraint for people: "friction at contact 2 (f3)"."""
    @property
    def contact(self) -> Optional[int]:
        """The contact of the binding constraint, or None."""
    @property
    def mode(self) -> str:
        """"continuation" or "linear"."""
    @property
    def active(self) -> List[Constraint]: ...
    @property
    def limit(self) -> LimitState: ...
    @property
    def steps(self) -> int: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def unresisted(self) -> Optional[FloatArray]:
        """For an uncontrollable direction, the unresisted unit wrench in W, (6,)."""
    def to_dict(self) -> Dict[str, Any]: ...

class Preload:
    """A placed and preloaded grasp (docs/model.md section 4)."""

    @property
    def q_placed(self) -> FloatArray:
        """Joint values at placement, before the squeeze (rad or m), (n_q,)."""
    @property
    def q(self) -> FloatArray:
        """Joint values after the squeeze (rad or m), (n_q,)."""
    @property
    def q_ref(self) -> FloatArray:
        """Servo set-points q_ref = q + C_q J^T f (rad or m), (n_q,)."""
    @property
    def f_c(self) -> FloatArray:
        """Contact forces in the contact frames (N), (n, 3)."""
    @property
    def m_n(self) -> FloatArray:
        """Each contact's moment about its inward normal (N m), shape (n,): a soft contact's m_n, 0 at a point contact."""
    @property
    def f_hat(self) -> FloatArray:
        """The unit squeeze pattern, (n, 3)."""
    @property
    def m_n_hat(self) -> FloatArray:
        """The squeeze pattern's moment about each normal (N m per N of squeeze), shape (n,)."""
    @property
    def p_wo(self) -> FloatArray:
        """Object position p_WO (m), (3,)."""
    @property
    def r_wo(self) -> FloatArray:
        """Object rotation R_WO, (3, 3)."""
    @property
    def p_oc(self) -> FloatArray:
        """Contact frame origins p_OC in O (m), (n, 3)."""
    @property
    def r_oc(self) -> FloatArray:
        """Contact frame rotations R_OC, (n, 3, 3)."""
    @property
    def untracked(self) -> FloatArray:
        """Pad compression each finger could not follow (m), (n,)."""
    @property
    def g_rank(self) -> int: ...
    @property
    def net_wrench(self) -> float: ...
    @property
    def ik_tolerance(self) -> float: ...
    @property
    def track_tolerance(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Table:
    """The scenario's table: alpha_max per direction (rows) and object variant (columns)."""

    @property
    def directions(self) -> List[str]: ...
    @property
    def variants(self) -> List[str]: ...
    @property
    def cells(self) -> List[List[AlphaMaxResult]]: ...
    @property
    def preload_forces(self) -> FloatArray:
        """Preload forces per column (N, contact frames), (variants, n, 3)."""
    @property
    def preload_untracked(self) -> FloatArray:
        """(variants, n), m."""
    @property
    def mode(self) -> str: ...
    @property
    def squeeze_lambda(self) -> float: ...
    def alpha_max(self) -> FloatArray:
        """alpha_max of every cell, (directions, variants)."""
    def to_json(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

class SqueezeResult:
    """The optimal internal forces of fixed contacts (docs/model.md section 6)."""

    @property
    def status(self) -> str:
        """"optimal", "almost_optimal", "capped", "unbounded", "infeasible", "solver_failed"."""
    @property
    def has_solution(self) -> bool: ...
    @property
    def infeasibility(self) -> Optional[str]: ...
    @property
    def directions(self) -> List[str]: ...
    @property
    def margin(self) -> float: ...
    @property
    def squeeze_lambda(self) -> float: ...
    @property
    def energy(self) -> float: ...
    @property
    def f_int(self) -> FloatArray:
        """Internal forces in the contact frames (N), (n, 3)."""
    @property
    def y(self) -> FloatArray: ...
    @property
    def alpha(self) -> FloatArray:
        """The programme's alpha_j per task direction, (m,)."""
    @property
    def alpha_linear(self) -> FloatArray:
        """Closed-form alpha_max per task direction with f_int, (m,)."""
    @property
    def binding(self) -> List[Constraint]: ...
    @property
    def iterations(self) -> int: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

class DirectionMargin:
    """alpha_max of a planned grasp along one task direction, against its requirement."""

    @property
    def name(self) -> str: ...
    @property
    def alpha_max(self) -> float: ...
    @property
    def required(self) -> float: ...
    @property
    def margin(self) -> float:
        """alpha_max / required."""
    @property
    def binding(self) -> Constraint: ...
    @property
    def limit(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Contact:
    """A contact of a planned grasp, in O."""

    @property
    def finger(self) -> str: ...
    @property
    def x(self) -> Optional[float]:
        """Beam: axial position in O (m)."""
    @property
    def side(self) -> Optional[str]:
        """Beam: "+y", "-y", "+z" or "-z"."""
    @property
    def surface(self) -> Optional[Dict[str, Any]]: ...
    @property
    def p_oc(self) -> FloatArray:
        """Contact point in O (m), (3,)."""
    @property
    def normal_oc(self) -> FloatArray:
        """Inward unit normal in O, (3,)."""
    def to_dict(self) -> Dict[str, Any]: ...

class Candidate:
    """A feasible, fully evaluated grasp design of the planner."""

    @property
    def index(self) -> int: ...
    @property
    def phase(self) -> str: ...
    @property
    def score(self) -> float:
        """Worst-case margin min_j alpha_max_j / s_j."""
    @property
    def worst(self) -> int: ...
    @property
    def squeeze_lambda(self) -> float: ...
    @property
    def energy(self) -> float: ...
    @property
    def contacts(self) -> List[Contact]: ...
    @property
    def joints(self) -> List[str]: ...
    @property
    def kp(self) -> FloatArray:
        """Servo gains in q order (N m/rad, N/m prismatic), (n_q,)."""
    @property
    def gain_scale(self) -> FloatArray: ...
    @property
    def directions(self) -> List[DirectionMargin]: ...
    @property
    def alpha_max(self) -> FloatArray:
        """(m,)."""
    @property
    def margins(self) -> FloatArray:
        """(m,)."""
    @property
    def preload_forces(self) -> FloatArray:
        """(n, 3), N in the contact frames."""
    def to_dict(self) -> Dict[str, Any]: ...

class InfeasibleCounts:
    """Infeasible candidates by reason."""

    @property
    def unreachable(self) -> int: ...
    @property
    def singular(self) -> int: ...
    @property
    def energy(self) -> int: ...
    @property
    def layout(self) -> int: ...
    @property
    def no_squeeze(self) -> int: ...
    @property
    def unstable(self) -> int: ...
    @property
    def collision(self) -> int: ...
    @property
    def other(self) -> int: ...
    def to_dict(self) -> Dict[str, int]: ...

class Counts:
    """What the planner evaluated."""

    @property
    def evaluated(self) -> int: ...
    @property
    def global_phase(self) -> int: ...
    @property
    def refine_phase(self) -> int: ...
    @property
    def feasible(self) -> int: ...
    @property
    def pruned(self) -> int: ...
    @property
    def infeasible(self) -> int: ...
    @property
    def by_reason(self) -> InfeasibleCounts: ...
    @property
    def alpha_max_evaluations(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...

class PlanResult:
    """The planner's result (what ``graspwell plan --json`` prints)."""

    @property
    def scenario(self) -> Path: ...
    @property
    def seed(self) -> int: ...
    @property
    def budget(self) -> int: ...
    @property
    def interrupted(self) -> bool: ...
    @property
    def complete(self) -> bool: ...
    @property
    def directions(self) -> List[str]: ...
    @property
    def wrenches(self) -> FloatArray:
        """Task direction wrenches in W, (m, 6)."""
    @property
    def required(self) -> FloatArray:
        """Required magnitudes s_j, (m,)."""
    @property
    def best(self) -> Optional[Candidate]: ...
    @property
    def top(self) -> List[Candidate]: ...
    @property
    def counts(self) -> Counts: ...
    @property
    def infeasible_examples(self) -> List[Tuple[str, int, str]]: ...
    @property
    def no_feasible(self) -> Optional[Tuple[str, str]]: ...
    @property
    def score(self) -> Optional[float]: ...
    @property
    def squeeze_lambda(self) -> Optional[float]: ...
    def alpha_max(self) -> FloatArray: ...
    def margins(self) -> FloatArray: ...
    def to_json(self) -> str: ...
    def out_file_json(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

@dataclass(frozen=True)
class JobReport:
    name: str
    status: str
    file: Optional[Path] = ...
    score: Optional[float] = ...
    seconds: Optional[float] = ...
    error: Optional[str] = ...
    def to_dict(self) -> Dict[str, Any]: ...

class Scenario:
    @staticmethod
    def from_file(path: PathLike) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, path: PathLike = ...) -> Scenario: ...
    @staticmethod
    def from_dict(data: Dict[str, Any], path: PathLike = ...) -> Scenario: ...
    @property
    def path(self) -> Path: ...
    @property
    def directions(self) -> List[str]: ...
    @property
    def variants(self) -> List[str]: ...
    @property
    def contact_fingers(self) -> List[str]: ...
    @property
    def linear(self) -> bool: ...
    @property
    def hand(self) -> Hand: ...
    def preload(self, variant: int = ...) -> Preload: ...
    def alpha_max(
        self,
        direction: Union[int, VectorLike] = ...,
        linear: Optional[bool] = ...,
        variant: int = ...,
    ) -> AlphaMaxResult: ...
    def alpha_max_all(self, linear: Optional[bool] = ..., variant: int = ...) -> List[AlphaMaxResult]: ...
    def evaluate(self, linear: bool = ...) -> Table: ...

def load_hand(
    path: PathLike, tips: Optional[Sequence[Union[str, Tuple[str, VectorLike]]]] = ...
) -> Hand: ...
def optimize_squeeze(scenario: Union[Scenario, PathLike], task: PathLike) -> SqueezeResult: ...
def plan(
    scenario: Union[Scenario, PathLike],
    task: PathLike,
    budget: Optional[int] = ...,
    seed: Optional[int] = ...,
    threads: Optional[int] = ...,
    top: Optional[int] = ...,
    progress: Optional[Callable[[int, int, Optional[float]], Any]] = ...,
) -> PlanResult: ...
def read_jobs(jobs: Union[PathLike, Sequence[Dict[str, Any]]]) -> List[Dict[str, Any]]: ...
def run_job(
    job: Dict[str, Any],
    out: PathLike,
    threads: Optional[int] = ...,
    budget: Optional[int] = ...,
    seed: Optional[int] = ...,
    top: Optional[int] = ...,
) -> JobReport: ...
def batch(
    jobs: Union[PathLike, Sequence[Dict[str, Any]]],
    out: PathLike,
    threads: Optional[int] = ...,
    budget: Optional[int] = ...,
    seed: Optional[int] = ...,
    top: Optional[int] = ...,
) -> List[JobReport]: ...
