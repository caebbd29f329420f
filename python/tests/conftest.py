"""Fixtures: the repository root and the command line's release binary, whose --json
output is the reference the Python results must equal bit for bit."""

import os
import signal
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """The release binary (GRASPWELL_BIN, or target/release/graspwell, built if absent)."""
    env = os.environ.get("GRASPWELL_BIN")
    if env:
        return Path(env)
    exe = ROOT / "target" / "release" / "graspwell"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "graspwell"], cwd=ROOT, check=True)
    return exe


# A shell without job control (a script's `cmd &`, nohup) starts its background jobs
# with SIGINT ignored, and Python then leaves it ignored: neither Ctrl-C nor
# `_thread.interrupt_main()` (which does nothing for an ignored signal) would reach a
# plan, and the interrupt tests would test how the suite was started. They run with
# Python's default handler, as an interactive session has.
SIGINT_DEFAULT = "import signal; signal.signal(signal.SIGINT, signal.default_int_handler)"


@pytest.fixture
def sigint_default():
    """SIGINT raises KeyboardInterrupt in the main thread (Python's default handler)
    for the test, whatever the disposition the suite inherited; restored after it."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def run_cli(cli: Path, *args: str) -> str:
    """stdout of the command line, run from the repository root (paths as the README's)."""
    p = subprocess.run([str(cli), *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode in (0, 3), f"graspwell {' '.join(args)} failed ({p.returncode}): {p.stderr}"
    return p.stdout
