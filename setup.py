"""The build step of ``pip install --no-build-isolation .`` (pyproject.toml;
docs/python.md, "Installing with pip"): the extension precon._precon is the
CMake target precon_python, built in a CMake tree of its own
(build-python/cmake, or PRECON_CMAKE_BUILD_DIR: an existing tree, such as
build/, built incrementally) and copied into the wheel with the package's
Python files, stubs and py.typed. setuptools' own files go to build-python/
too, out of the CMake tree and the sources."""

import os
import re
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = Path(__file__).resolve().parent
WORK = SOURCE / "build-python"


def project_version() -> str:
    """The version CMakeLists.txt's project() gives (the module's __version__)."""
    text = (SOURCE / "CMakeLists.txt").read_text()
    return re.search(r"project\(precon VERSION ([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    """Configures (once) and builds the CMake target precon_python, then
    copies the extension where setuptools puts it in the wheel."""

    def build_extension(self, ext: Extension) -> None:
        tree = Path(os.environ.get("PRECON_CMAKE_BUILD_DIR") or WORK / "cmake").resolve()
        if not (tree / "CMakeCache.txt").exists():
            self.spawn(["cmake", "-S", str(SOURCE), "-B", str(tree),
                        "-DCMAKE_BUILD_TYPE=Release", "-DPRECON_BUILD_PYTHON=ON",
                        "-DPRECON_BUILD_TESTS=OFF", "-DPRECON_INSTALL=OFF",
                        f"-DPRECON_PYTHON_EXECUTABLE={sys.executable}"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        self.spawn(["cmake", "--build", str(tree), "--target", "precon_python",
                    "--parallel", jobs])
        built = sorted((tree / "python" / "precon").glob("_precon*.so"))
        if not built:
            raise RuntimeError(f"no _precon*.so in {tree / 'python' / 'precon'}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        self.copy_file(str(built[-1]), str(target))


WORK.mkdir(exist_ok=True)
setup(
    version=project_version(),
    ext_modules=[CMakeExtension("precon._precon")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(WORK / "setuptools")},
             "egg_info": {"egg_base": str(WORK)}},
)
