cmake_minimum_required(VERSION 3.20)
project(precon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Learning to generalize from demonstrations: precondition graphs")

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Reuse compiled objects across build directories when ccache is there.
find_program(PRECON_CCACHE ccache)
if(PRECON_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PRECON_CCACHE})
endif()
option(PRECON_BUILD_TESTS "Build the tests" ON)
option(PRECON_BUILD_BENCH "Build the benchmarks" ON)
option(PRECON_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings as a private interface target: they apply to precon's own code only.
add_library(precon_warnings INTERFACE)
target_compile_options(precon_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast>
  # GCC 12 reports false -Wrestrict warnings inside std::string (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_library(precon
  src/amount.cpp
  src/catalogue.cpp
  src/check.cpp
  src/constraints.cpp
  src/generalize_policy.cpp
  src/generate.cpp
  src/huge_pages.cpp
  src/merge.cpp
  src/decompose.cpp
  src/demonstration.cpp
  src/event_log.cpp
  src/error.cpp
  src/json.cpp
  src/model.cpp
  src/model_io.cpp
  src/normalize.cpp
  src/policy.cpp
  src/precondition_graph.cpp
  src/prefix_index.cpp
  src/random.cpp
  src/run.cpp
  src/session.cpp
  src/protocol.cpp
  src/serve_check.cpp
  src/serve_sensing.cpp
  src/kitchen.cpp
  src/task.cpp
  src/task_io.cpp
  src/text_checks.cpp
  src/thesis.cpp
  src/describe.cpp
  src/scene.cpp
  src/segment.cpp
  src/track_gen.cpp
  src/dot.cpp
  src/process.cpp
  src/report.cpp
)
add_library(precon::precon ALIAS precon)
target_compile_features(precon PUBLIC cxx_std_20)
target_include_directories(precon
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(precon PUBLIC nlohmann_json::nlohmann_json PRIVATE yaml-cpp precon_warnings)

add_subdirectory(apps/precon)

if(PRECON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PRECON_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(PRECON_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

add_executable(session_example examples/session_example.cpp)
set_target_properties(session_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
target_link_libraries(session_example PRIVATE precon::precon)
