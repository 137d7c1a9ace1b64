include(${PROJECT_SOURCE_DIR}/examples/thesis/scenarios.cmake)

set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_examples.cpp)
# A list cannot pass through add_custom_command as one argument: join with "|".
string(REPLACE ";" "|" embed_inputs "${PRECON_THESIS_SCENARIOS}")
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} "-DINPUTS=${embed_inputs}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${PRECON_THESIS_SCENARIOS} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the thesis scenarios"
  VERBATIM)

add_executable(precon_cli
  main.cpp
  cli_common.cpp
  cli_warnings.cpp
  world_option.cpp
  log_options.cpp
  process.cpp
  progress_bar.cpp
  cmd_demo.cpp
  cmd_explain.cpp
  cmd_ask.cpp
  ask_terminal.cpp
  line_editor.cpp
  cmd_check.cpp
  cmd_compare.cpp
  cmd_graph.cpp
  cmd_learn.cpp
  cmd_report.cpp
  demo_reports.cpp
  cmd_run.cpp
  cmd_serve.cpp
  cmd_web.cpp
  cmd_interactive.cpp
  cmd_simulate.cpp
  cmd_segment.cpp
  cmd_generate_tracks.cpp
  cmd_generate.cpp
  cmd_merge.cpp
  cmd_eval.cpp
  ${embedded}
)
# Two unity batches of fifteen sources, not four of eight: each batch parses
# CLI11 and generates its inline code again (docs/development.md, "Build and
# test times").
set_target_properties(precon_cli PROPERTIES UNITY_BUILD_BATCH_SIZE 15 OUTPUT_NAME precon RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(precon_cli PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
# The subcommand files at -O1 in an optimized build: they set up options
# (CLI11) and call the libraries, which do the work at the build type's
# level; -O1 compiles the two batches in 49% of -O3's time (62 -> 31
# CPU-seconds, stop 51), and the commands of docs/performance.md's issue 32
# table run as fast.
target_compile_options(precon_cli PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
target_link_libraries(precon_cli PRIVATE precon::precon_tools CLI11::CLI11 precon_warnings)
# Line editing and history for `precon interactive` and `precon ask` at a
# terminal (Debian's libedit-dev, scripts/setup.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
target_link_libraries(precon_cli PRIVATE PkgConfig::LIBEDIT)
