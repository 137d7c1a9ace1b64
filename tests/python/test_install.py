"""`cmake --install` puts the package where the interpreter finds it under
the prefix (docs/python.md): installed into a fresh prefix, it imports from
there, and the build tree documents the same import."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest


def test_installed_package_imports(tmp_path):
    build = os.environ.get("PRECON_BUILD_DIR")
    if not build:
        pytest.skip("PRECON_BUILD_DIR not set (ctest sets it)")
    cache = (Path(build) / "CMakeCache.txt").read_text()
    relative = re.search(r"^PRECON_PYTHON_INSTALL_DIR:STRING=(.*)$", cache, re.M).group(1)
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix), "--component",
                    "python"], check=True, capture_output=True, timeout=120)
    package = prefix / relative / "precon"
    assert (package / "__init__.py").exists() and (package / "py.typed").exists()
    assert list(package.glob("_precon*.so"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(prefix / relative)
    done = subprocess.run([sys.executable, "-c",
                           "import precon; print(precon.__file__, precon.__version__)"],
                          env=env, capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(str(package / "__init__.py"))


def test_debian_prefix_usr_is_dist_packages():
    import sysconfig
    if "deb_system" not in sysconfig.get_scheme_names():
        pytest.skip("not Debian's interpreter")
    assert "/usr/lib/python3/dist-packages" in sys.path
