# The two commands of the README: `make demo` and `make test`.
PRESET ?= default
BUILD_DIR ?= build
# More cache settings for a fresh build tree's configure, e.g. CI's
# CMAKE_ARGS=-DCMAKE_CXX_FLAGS=-Werror (a warning of g++ fails CI).
CMAKE_ARGS ?=

.PHONY: demo test test-fast build build-bench configure-demo configure-test bench bench-smoke asan clean format

# Only what the demo needs: the build's and the demo's packages, the program.
demo: configure-demo
	cmake --build --preset $(PRESET) --target precon_cli
	./$(BUILD_DIR)/precon demo --reports $(BUILD_DIR)/reports

# Everything: the test packages, every target, every test. Three at a time
# on two cores: the browser test keeps half a core busy over its minute
# (33 CPU-seconds in 64 s: it waits on Chromium and on precon web), and the
# third test fills what it leaves (docs/development.md, "Build and test times").
test: build
	ctest --preset $(PRESET) --output-on-failure -j3

# While working: everything but the tests labelled slow (browser, packaging,
# Python, soak, fault injection), a minute or two (docs/development.md).
test-fast: build
	ctest --preset fast -j2

build: configure-test
	cmake --build --preset $(PRESET)

# A build tree made by `make demo` has no tests; `make test` turns them on
# (and needs their packages). A tree that has them keeps them.
configure-demo:
	@./scripts/setup.sh demo
	@[ -f $(BUILD_DIR)/build.ninja ] || cmake --preset $(PRESET) -DPRECON_BUILD_TESTS=OFF -DPRECON_BUILD_BENCH=OFF $(CMAKE_ARGS)

configure-test:
	@./scripts/setup.sh test
	@if [ ! -f $(BUILD_DIR)/build.ninja ] || grep -q '^PRECON_BUILD_TESTS:BOOL=OFF' $(BUILD_DIR)/CMakeCache.txt; then \
	  cmake --preset $(PRESET) -DPRECON_BUILD_TESTS=ON -DPRECON_BUILD_BENCH=ON $(CMAKE_ARGS); fi

# The benchmarks are not in `all` (bench/CMakeLists.txt): these build them all,
# so that CI's bench-smoke keeps every one of them compiling.
build-bench: build
	cmake --build --preset $(PRESET) --target precon_benchmarks

bench: build-bench
	./$(BUILD_DIR)/bench/precon_bench
	PRECON_BENCH_SCALE=full ./$(BUILD_DIR)/bench/precon_scale_bench
	PRECON_BENCH_SCALE=full ./$(BUILD_DIR)/bench/precon_parameters_bench --accuracy
	PRECON_BENCH_SCALE=full ./$(BUILD_DIR)/bench/precon_parameters_bench

# The scale benchmarks with N <= 1,000 (CI, under two minutes): docs/performance.md;
# the parameters benchmark's quick table and speed (docs/learning.md).
bench-smoke: build-bench
	PRECON_BENCH_SCALE=quick ./$(BUILD_DIR)/bench/precon_scale_bench --benchmark_min_time=0.05
	PRECON_BENCH_SCALE=quick ./$(BUILD_DIR)/bench/precon_parameters_bench --accuracy
	PRECON_BENCH_SCALE=quick ./$(BUILD_DIR)/bench/precon_parameters_bench --benchmark_min_time=0.05

# The sanitizer pass as CI runs it (scripts/sanitizers.sh): the plain build's
# test times, when it has them, order its tests.
asan:
	@./scripts/setup.sh test
	./scripts/sanitizers.sh $(wildcard $(BUILD_DIR)/Testing/Temporary/CTestCostData.txt)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-debug build-asan build-clang build-fuzz
