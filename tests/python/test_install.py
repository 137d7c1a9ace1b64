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


def test_pip_installs_the_package_without_build_isolation(tmp_path, source_dir):
    """pyproject.toml and setup.py (docs/python.md, "Installing with pip"):
    ``pip install --no-build-isolation`` with the system's setuptools, into a
    throwaway venv, builds the extension through CMake (here the build tree
    ctest runs in, already up to date: PRECON_CMAKE_BUILD_DIR) and installs
    a package that imports and learns. A copy of the files pip reads is
    installed, so that nothing is written into the source tree."""
    build = os.environ.get("PRECON_BUILD_DIR")
    if not build:
        pytest.skip("PRECON_BUILD_DIR not set (ctest sets it)")
    import shutil
    tree = tmp_path / "src"
    for name in ("pyproject.toml", "setup.py", "README.md", "LICENSE", "CMakeLists.txt"):
        (tree / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source_dir / name, tree / name)
    shutil.copytree(source_dir / "python" / "precon", tree / "python" / "precon",
                    ignore=shutil.ignore_patterns("__pycache__"))
    venv = tmp_path / "venv"
    made = subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages",
                           str(venv)], capture_output=True, text=True, timeout=120)
    if made.returncode != 0:
        pytest.skip("no venv with pip (Debian: python3-venv): " + made.stderr[-200:])
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PRECON_CMAKE_BUILD_DIR"] = build
    env["PIP_NO_INDEX"] = "1"  # nothing from the network
    done = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation",
                           "--no-deps", "--no-cache-dir", str(tree)],
                          env=env, capture_output=True, text=True, cwd=tmp_path, timeout=240)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    check = subprocess.run(
        [str(venv / "bin" / "python"), "-c",
         "import precon, sys; m = precon.learn(sys.argv[1]); "
         "print(precon.__file__, precon.__version__, m.demonstration_count)",
         str(source_dir / "examples" / "chapter3.txt")],
        env=env, capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert check.returncode == 0, check.stderr
    where, version, count = check.stdout.split()
    assert where.startswith(str(venv)) and count == "3"
    assert version == precon_version()
    assert not (tree / "python" / "precon.egg-info").exists()


def precon_version() -> str:
    import precon
    return precon.__version__
