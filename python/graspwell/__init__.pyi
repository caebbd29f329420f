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
    def lower(self) -> List[float]: ...
    @property
    def upper(self) -> List[float]: ...
    @property
    def effort(self) -> List[float]: ...
    @property
    def kp(self) -> List[float]: ...
    def mid_configuration(self) -> List[float]: ...

@dataclass(frozen=True)
class LimitState:
    f_c: FloatArray
    displacement: FloatArray
    rotation: FloatArray
    q: FloatArray
    torques: FloatArray
    energy: float
    work: float
    max_residual: float
    max_residual_rel: float

@dataclass(frozen=True)
class AlphaMaxResult:
    alpha_max: float
    binding_label: str
    binding: Dict[str, Any]
    active: List[Dict[str, Any]]
    limit: LimitState
    steps: int
    evaluations: int

@dataclass(frozen=True)
class Preload:
    q_placed: FloatArray
    q: FloatArray
    q_ref: FloatArray
    f_c: FloatArray
    f_hat: FloatArray
    p_wo: FloatArray
    r_wo: FloatArray
    p_oc: FloatArray
    r_oc: FloatArray
    g_rank: int
    net_wrench: float

@dataclass(frozen=True)
class Table:
    directions: List[str]
    variants: List[str]
    cells: List[List[AlphaMaxResult]]
    preload_forces: FloatArray
    mode: str
    squeeze_lambda: float
    def alpha_max(self) -> FloatArray: ...
    def to_json(self) -> str: ...

@dataclass(frozen=True)
class SqueezeResult:
    status: str
    margin: float
    squeeze_lambda: float
    energy: float
    f_int: FloatArray
    alpha: FloatArray
    alpha_linear: FloatArray
    data: Dict[str, Any]
    def to_json(self) -> str: ...

@dataclass(frozen=True)
class PlanResult:
    seed: int
    budget: int
    interrupted: bool
    best: Optional[Dict[str, Any]]
    top: List[Dict[str, Any]]
    counts: Dict[str, Any]
    data: Dict[str, Any]
    @property
    def score(self) -> Optional[float]: ...
    @property
    def squeeze_lambda(self) -> Optional[float]: ...
    def alpha_max(self) -> FloatArray: ...
    def to_json(self) -> str: ...
    def out_file_json(self) -> str: ...

@dataclass(frozen=True)
class JobReport:
    name: str
    status: str
    file: Optional[Path] = ...
    score: Optional[float] = ...
    seconds: Optional[float] = ...
    error: Optional[str] = ...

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
