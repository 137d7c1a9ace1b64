# The two commands of the README: `make demo` and `make test`.
PRESET ?= default
BUILD_DIR ?= build

.PHONY: demo test build setup bench asan clean format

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

asan: setup
	cmake --preset asan && cmake --build --preset asan && ctest --preset asan -j2

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-debug build-asan
