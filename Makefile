# The two commands of the README: `make demo` and `make test`.
PRESET ?= default
BUILD_DIR ?= build

.PHONY: demo test build setup bench bench-smoke asan clean format

demo: build
	./$(BUILD_DIR)/precon demo --reports $(BUILD_DIR)/reports

test: build
	ctest --preset $(PRESET) --output-on-failure -j2

build: setup
	@[ -f $(BUILD_DIR)/build.ninja ] || cmake --preset $(PRESET)
	cmake --build --preset $(PRESET)

setup:
	@./scripts/setup.sh

bench: build
	./$(BUILD_DIR)/bench/precon_bench
	PRECON_BENCH_SCALE=full ./$(BUILD_DIR)/bench/precon_scale_bench

# The scale benchmarks with N <= 1,000 (CI, under two minutes): docs/performance.md.
bench-smoke: build
	PRECON_BENCH_SCALE=quick ./$(BUILD_DIR)/bench/precon_scale_bench --benchmark_min_time=0.05

asan: setup
	cmake --preset asan && cmake --build --preset asan && ctest --preset asan -j2

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-debug build-asan
