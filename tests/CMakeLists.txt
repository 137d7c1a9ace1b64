find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/examples/thesis/scenarios.cmake)

# Unit, scenario and property tests of the library.
add_executable(precon_tests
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
  test_support.cpp
)
target_include_directories(precon_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_tests PRIVATE precon::precon GTest::gtest_main rapidcheck yaml-cpp precon_warnings)
target_compile_options(precon_tests PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-pedantic -Wno-conversion -Wno-old-style-cast>)
target_compile_definitions(precon_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(precon_tests DISCOVERY_TIMEOUT 60)

# The command-line program, run as a separate process.
add_executable(precon_cli_tests cli_test.cpp test_support.cpp)
target_include_directories(precon_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_cli_tests PRIVATE precon::precon GTest::gtest_main)
target_compile_definitions(precon_cli_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_cli_tests precon_cli)
gtest_discover_tests(precon_cli_tests DISCOVERY_TIMEOUT 60)

# The catalogue of bad inputs, tests/data/bad/cases.yaml.
add_executable(precon_bad_input_tests bad_input_test.cpp test_support.cpp)
target_include_directories(precon_bad_input_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_bad_input_tests PRIVATE precon::precon GTest::gtest_main yaml-cpp)
target_compile_definitions(precon_bad_input_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_bad_input_tests precon_cli)
gtest_discover_tests(precon_bad_input_tests DISCOVERY_TIMEOUT 60)

# serve and interactive, run as separate processes over pipes and a pseudo-terminal.
add_executable(precon_serve_process_tests serve_process_test.cpp interactive_test.cpp
  serve_robustness_test.cpp test_support.cpp)
target_include_directories(precon_serve_process_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_serve_process_tests PRIVATE precon::precon GTest::gtest_main util pthread)
target_compile_definitions(precon_serve_process_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_serve_process_tests precon_cli)
gtest_discover_tests(precon_serve_process_tests DISCOVERY_TIMEOUT 60)

# Sensing (docs/sensing.md): segmentation and generated tracks, and their commands.
add_executable(precon_sensing_tests segment_test.cpp track_gen_test.cpp test_support.cpp)
target_include_directories(precon_sensing_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_sensing_tests PRIVATE precon::precon GTest::gtest_main rapidcheck)
target_compile_definitions(precon_sensing_tests PRIVATE PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(precon_sensing_tests DISCOVERY_TIMEOUT 60)
add_executable(precon_sensing_cli_tests sensing_cli_test.cpp test_support.cpp)
target_include_directories(precon_sensing_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_sensing_cli_tests PRIVATE precon::precon GTest::gtest_main)
target_compile_definitions(precon_sensing_cli_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_sensing_cli_tests precon_cli)
gtest_discover_tests(precon_sensing_cli_tests DISCOVERY_TIMEOUT 60)

# Pictures: DOT read back by Graphviz, the HTML report in headless Chromium
# (docs/visualization.md), and graph/report/demo --reports as processes.
add_executable(precon_visual_tests dot_test.cpp report_test.cpp visual_support.cpp
                                   test_support.cpp)
target_include_directories(precon_visual_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_visual_tests PRIVATE precon::precon GTest::gtest_main rapidcheck
                                                  yaml-cpp)
target_compile_definitions(precon_visual_tests PRIVATE PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(precon_visual_tests DISCOVERY_TIMEOUT 60)

add_executable(precon_graph_cli_tests graph_render_test.cpp visual_support.cpp test_support.cpp)
target_include_directories(precon_graph_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_graph_cli_tests PRIVATE precon::precon GTest::gtest_main)
target_compile_definitions(precon_graph_cli_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_graph_cli_tests precon_cli)
gtest_discover_tests(precon_graph_cli_tests DISCOVERY_TIMEOUT 60)

# The constraint model, the generalize planner and check (docs/constraints.md).
add_executable(precon_constraints_tests constraints_test.cpp generalize_test.cpp check_test.cpp
  constraints_property_test.cpp test_support.cpp)
target_include_directories(precon_constraints_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_constraints_tests PRIVATE precon::precon GTest::gtest_main rapidcheck)
target_compile_definitions(precon_constraints_tests PRIVATE PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(precon_constraints_tests DISCOVERY_TIMEOUT 60)
add_executable(precon_explain_cli_tests explain_cli_test.cpp test_support.cpp)
target_include_directories(precon_explain_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_explain_cli_tests PRIVATE precon::precon GTest::gtest_main)
target_compile_definitions(precon_explain_cli_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_explain_cli_tests precon_cli)
gtest_discover_tests(precon_explain_cli_tests DISCOVERY_TIMEOUT 60)

# Synthetic tasks, incremental learning and merging (docs/performance.md, docs/cli.md).
add_executable(precon_scale_tests generate_test.cpp incremental_property_test.cpp
  scale_cli_test.cpp test_support.cpp)
target_include_directories(precon_scale_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_scale_tests PRIVATE precon::precon GTest::gtest_main rapidcheck)
target_compile_definitions(precon_scale_tests PRIVATE
  PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRECON_BINARY="$<TARGET_FILE:precon_cli>")
add_dependencies(precon_scale_tests precon_cli)
gtest_discover_tests(precon_scale_tests DISCOVERY_TIMEOUT 60)
