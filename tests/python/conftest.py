"""Shared fixtures of the Python module's tests (docs/python.md).

ctest runs them (tests/CMakeLists.txt, python.pytest) with PYTHONPATH at the
build tree's python/ folder, PRECON_BINARY the CLI and PRECON_BUILD_DIR the
build tree. By hand:

    PYTHONPATH=build/python PRECON_BINARY=build/precon PRECON_BUILD_DIR=build \
        /usr/bin/python3 -m pytest -p no:cacheprovider tests/python
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.dont_write_bytecode = True  # nothing written into the source tree

# Subprocesses (the examples, Dask's workers) run elsewhere: absolute paths.
os.environ["PYTHONPATH"] = os.pathsep.join(
    str(Path(p).resolve()) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)

SOURCE = Path(os.environ.get("PRECON_SOURCE_DIR", Path(__file__).resolve().parents[2]))
THESIS = sorted((SOURCE / "examples" / "thesis").glob("*.yaml"))


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return SOURCE


@pytest.fixture(scope="session")
def precon_binary() -> str:
    binary = os.environ.get("PRECON_BINARY")
    if not binary:
        build = os.environ.get("PRECON_BUILD_DIR")
        binary = str(Path(build) / "precon") if build else ""
    if not binary or not Path(binary).exists():
        pytest.fail("set PRECON_BINARY to the precon program (ctest does)")
    return binary


def run_cli(binary: str, *args: str, cwd=None) -> str:
    """Runs the precon program; its stdout (exit 0 expected)."""
    done = subprocess.run([binary, *args], capture_output=True, text=True, cwd=cwd,
                          timeout=60)
    assert done.returncode == 0, (args, done.stderr)
    return done.stdout


@pytest.fixture(scope="session")
def cli(precon_binary):
    return lambda *args, cwd=None: run_cli(precon_binary, *args, cwd=cwd)


@pytest.fixture(scope="session")
def cluster():
    """A Dask cluster of 2 worker processes on 127.0.0.1, no dashboard; closed
    at the end of the session."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None,
                                  silence_logs=40) as c:
        with distributed.Client(c) as client:
            yield client
