"""The exceptions of graspwell.

Every library error is a :class:`GraspwellError` carrying the library's message and,
where the library names them, the ``file`` and the ``field`` at fault (for example
``contact[2].x`` of a scenario file, or an argument name such as ``budget``).

- :class:`InputError` (also a ``ValueError``): a value in a file or an argument is
  malformed or out of range; :class:`FileError`, a subclass, when a file cannot be read.
- :class:`AnalysisError`: the analysis cannot proceed for a physical or numerical
  reason the library does not attribute to one input field.
- :class:`OutputError` (also an ``OSError``): a result could not be written.
- :class:`InternalError` (also a ``RuntimeError``): a bug; please report it.

Wrong Python types, shapes and dtypes raise the built-in ``TypeError``/``ValueError``
naming the argument before anything reaches the library.
"""

from __future__ import annotations

from typing import Optional

__all__ = [
    "GraspwellError",
    "InputError",
    "FileError",
    "AnalysisError",
    "OutputError",
    "InternalError",
]


class GraspwellError(Exception):
    """A failure reported by the graspwell library."""

    def __init__(self, message: str, file: Optional[str] = None, field: Optional[str] = None):
        super().__init__(message)
        #: The library's message (the command line prints the same after ``error:``).
        self.message = message
        #: The file at fault, where there is one.
        self.file = file
        #: The field or argument at fault, where there is one.
        self.field = field


class InputError(GraspwellError, ValueError):
    """Bad input: a value in a file or an argument is malformed or out of range."""


class FileError(InputError):
    """A file could not be read."""


class AnalysisError(GraspwellError):
    """The analysis cannot proceed (a physical or numerical cause)."""


class OutputError(GraspwellError, OSError):
    """A result could not be written."""

    def __init__(self, message: str, file: Optional[str] = None, field: Optional[str] = None):
        GraspwellError.__init__(self, message, file, field)

    def __str__(self) -> str:
        return self.message


class InternalError(GraspwellError, RuntimeError):
    """A bug in graspwell."""
