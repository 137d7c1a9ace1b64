#!/usr/bin/env bash
# Installs the Debian packages precon needs, only those that are missing.
#
#   scripts/setup.sh demo   what building precon and running `make demo` need
#   scripts/setup.sh test   that, and what the tests, sanitizers, fuzzers and
#                           benchmarks need (make test, CI)
#   scripts/setup.sh plot   gnuplot, for scripts/plot_performance.sh
#   scripts/setup.sh versions   only check the versions `test` relies on
#                           (node, chromium; see check_versions), install nothing
#
# Debian 12 (bookworm) is the oldest system it is for: its own packages are
# enough, nodejs 18 included.
set -euo pipefail

build=(make   # `make demo` itself: a minimal Debian 12 has none (run this script first)
       cmake ninja-build g++ pkg-config libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
       libedit-dev   # line editing in `precon interactive` and `precon ask`
       zlib1g-dev  # XES event logs, gzipped
       libcpp-httplib-dev)  # the HTTP server of `precon web`
demo=(graphviz)  # precon demo --reports draws the graphs with Graphviz
test=(
  clang libclang-rt-14-dev                       # the clang build and the fuzzers
  lld           # links the sanitizer build's programs 2.7 times as fast as GNU ld (scripts/sanitizers.sh)
  libgtest-dev librapidcheck-dev libbenchmark-dev
  chromium libxml2-utils                         # the HTML report in a browser, SVG checks
  nodejs        # the browser tests of `precon web` (tests/web/: playwright-core from npm, Node >= 18)
  python3                                        # the CaptainCook4D benchmark (scripts/)
  # The Python module (python/, docs/python.md): pybind11 against the system
  # interpreter, pandas/numpy in and out, sharded learning on Dask, its pytest suite.
  pybind11-dev python3-dev python3-pandas python3-numpy
  python3-dask python3-distributed python3-pytest python3-networkx
  python3-yaml                                   # its test reads tests/data/bad/cases.yaml
  python3-venv python3-setuptools python3-wheel  # pip install --no-build-isolation . (pyproject.toml)
  python3-mypy                                   # stubtest of the module's stubs
)
plot=(gnuplot-nox)

# The oldest Node the browser tests run on: tests/web pins playwright-core
# 1.61.1, its last release for Node 18 (Debian 12's nodejs); 1.62 and later
# need Node 20. tests/packaging/setup_versions_test.sh keeps the three
# (this, the lockfile's engines, browser_test.mjs) in agreement.
min_node_major=18

# What the tests rely on beyond the packages' names: a node on PATH (the one
# CMake finds) new enough for playwright-core, and a chromium for it to drive.
# Only bash builtins besides node itself, so that its test can fake both.
check_versions() {
  local node_version major
  if ! command -v node >/dev/null; then
    echo "setup: node is missing: the browser tests (tests/web) need Node $min_node_major or later (Debian's nodejs)" >&2
    return 1
  fi
  node_version="$(node --version 2>/dev/null)" || node_version="(node --version failed)"
  major="${node_version#v}"
  major="${major%%.*}"
  if ! [[ "$major" =~ ^[0-9]+$ ]] || [ "$major" -lt "$min_node_major" ]; then
    echo "setup: the browser tests (tests/web, playwright-core 1.61) need Node $min_node_major or later;" \
         "$(command -v node) is $node_version" >&2
    return 1
  fi
  if ! command -v chromium >/dev/null; then
    echo "setup: chromium is missing: the browser tests drive Debian's chromium (apt-get install chromium)" >&2
    return 1
  fi
}

packages=()
case "${1:-test}" in
  demo) packages=("${build[@]}" "${demo[@]}") ;;
  test) packages=("${build[@]}" "${demo[@]}" "${test[@]}") ;;
  plot) packages=("${plot[@]}") ;;
  versions) check_versions; exit ;;
  *) echo "usage: scripts/setup.sh demo|test|plot|versions" >&2; exit 2 ;;
esac

# The browser tests' npm packages (tests/web/package-lock.json, exactly), into
# tests/web/node_modules, when they are missing or not those of the lockfile.
web_modules() {
  [ "$1" = test ] || return 0
  local dir stamp
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/web"
  stamp="$dir/node_modules/.precon-package-lock.json"
  if [ -f "$stamp" ] && cmp -s "$stamp" "$dir/package-lock.json"; then return 0; fi
  command -v npm >/dev/null || { echo "setup: npm is missing (Debian's npm, or a nodejs that has it)" >&2; return 1; }
  echo "setup: npm ci --prefix tests/web"
  npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error
  cp "$dir/package-lock.json" "$stamp"
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  # Debian's nodejs comes without npm (NodeSource's has it).
  if [ "${1:-test}" = test ] && ! command -v npm >/dev/null; then
    $sudo apt-get install -y -qq --no-install-recommends npm
  fi
fi
# A node from elsewhere (nvm, NodeSource) may come first on PATH: say so
# here rather than as a failed browser test.
if [ "${1:-test}" = test ]; then check_versions; fi
web_modules "${1:-test}"
