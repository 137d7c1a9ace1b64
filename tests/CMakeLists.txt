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
