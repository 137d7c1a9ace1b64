"""The stubs (python/precon/_precon.pyi) against the module by mypy's
stubtest (docs/python.md, "Types"): no difference beyond the allowlist's,
each a limit of pybind11 or of stubtest. Skipped without Debian's
python3-mypy."""

import os
import subprocess
import sys

import pytest


def test_stubtest_finds_no_difference(tmp_path, source_dir):
    pytest.importorskip("mypy.stubtest")
    env = dict(os.environ)
    env["MYPY_FORCE_COLOR"] = "0"
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "precon",
         "--mypy-config-file", str(source_dir / "pyproject.toml"),
         "--allowlist", str(source_dir / "python" / "stubtest-allowlist.txt")],
        env=env, capture_output=True, text=True, cwd=tmp_path, timeout=240)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    # An allowlist entry that matches nothing is reported too: stale ones fail.
    assert "unused allowlist entry" not in done.stdout
