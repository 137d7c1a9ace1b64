#!/usr/bin/env bash
# Installs the Debian packages precon needs, only those that are missing.
#
#   scripts/setup.sh demo   what building precon and running `make demo` need
#   scripts/setup.sh test   that, and what the tests, sanitizers, fuzzers and
#                           benchmarks need (make test, CI)
#   scripts/setup.sh plot   gnuplot, for scripts/plot_performance.sh
set -euo pipefail

build=(cmake ninja-build g++ pkg-config libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
       libedit-dev)  # line editing in `precon interactive`
demo=(graphviz)  # precon demo --reports draws the graphs with Graphviz
test=(
  clang libclang-rt-14-dev                       # the clang build and the fuzzers
  libgtest-dev librapidcheck-dev libbenchmark-dev
  chromium libxml2-utils                         # the HTML report in a browser, SVG checks
  python3                                        # the CaptainCook4D benchmark (scripts/)
  # The Python module (python/, docs/python.md): pybind11 against the system
  # interpreter, pandas/numpy in and out, sharded learning on Dask, its pytest suite.
  pybind11-dev python3-dev python3-pandas python3-numpy
  python3-dask python3-distributed python3-pytest python3-networkx
  python3-yaml                                   # its test reads tests/data/bad/cases.yaml
)
plot=(gnuplot-nox)

packages=()
case "${1:-test}" in
  demo) packages=("${build[@]}" "${demo[@]}") ;;
  test) packages=("${build[@]}" "${demo[@]}" "${test[@]}") ;;
  plot) packages=("${plot[@]}") ;;
  *) echo "usage: scripts/setup.sh demo|test|plot" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
