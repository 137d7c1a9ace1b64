find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/examples/thesis/scenarios.cmake)

# precon_test(NAME SOURCES... [LIBS libs...] [RUNS_CLI]): a GoogleTest program
# linked with precon, its tests registered with ctest. RUNS_CLI: it runs the
# precon program as a process (PRECON_BINARY).
function(precon_test name)
  cmake_parse_arguments(T "RUNS_CLI" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS} test_support.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE precon::precon GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_RUNS_CLI)
    target_compile_definitions(${name} PRIVATE PRECON_BINARY="$<TARGET_FILE:precon_cli>")
    add_dependencies(${name} precon_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Unit, scenario and property tests of the library.
precon_test(precon_tests
  amount_test.cpp
  decompose_test.cpp
  demonstration_test.cpp
  normalize_test.cpp
  precondition_graph_test.cpp
  property_test.cpp
  scenario_test.cpp
  session_test.cpp
  serve_test.cpp
  kitchen_test.cpp
  task_io_test.cpp
  LIBS rapidcheck yaml-cpp precon_warnings)
target_compile_options(precon_tests PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-pedantic -Wno-conversion -Wno-old-style-cast>)

# The command-line program, run as a separate process.
precon_test(precon_cli_tests cli_test.cpp RUNS_CLI)

# The catalogue of bad inputs, tests/data/bad/cases.yaml.
precon_test(precon_bad_input_tests bad_input_test.cpp LIBS yaml-cpp RUNS_CLI)

# serve and interactive, run as separate processes over pipes and a pseudo-terminal.
precon_test(precon_serve_process_tests serve_process_test.cpp interactive_test.cpp
  serve_robustness_test.cpp LIBS util pthread RUNS_CLI)

# Sensing (docs/sensing.md): segmentation and generated tracks, and their commands.
precon_test(precon_sensing_tests segment_test.cpp track_gen_test.cpp LIBS rapidcheck)
precon_test(precon_sensing_cli_tests sensing_cli_test.cpp RUNS_CLI)

# Pictures: DOT read back by Graphviz, the HTML report in headless Chromium
# (docs/visualization.md), and graph/report/demo --reports as processes.
precon_test(precon_visual_tests dot_test.cpp report_test.cpp visual_support.cpp
  LIBS rapidcheck yaml-cpp)
precon_test(precon_graph_cli_tests graph_render_test.cpp visual_support.cpp RUNS_CLI)

# The constraint model, the generalize planner and check (docs/constraints.md).
precon_test(precon_constraints_tests constraints_test.cpp generalize_test.cpp check_test.cpp
  constraints_property_test.cpp LIBS rapidcheck)
precon_test(precon_generalize_speed_tests generalize_speed_property_test.cpp LIBS rapidcheck)
precon_test(precon_explain_cli_tests explain_cli_test.cpp RUNS_CLI)

# Synthetic tasks, incremental learning and merging (docs/performance.md, docs/cli.md).
precon_test(precon_scale_tests generate_test.cpp incremental_property_test.cpp event_log_test.cpp
  prefix_index_test.cpp model_io_test.cpp
  scale_cli_test.cpp LIBS rapidcheck RUNS_CLI)
