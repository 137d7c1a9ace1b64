find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/examples/thesis/scenarios.cmake)

# A test program's own sources compile at -O1 in an optimized build (the
# libraries they test stay at the build type's -O3): they
# are two thirds of a fresh build's compiling, and -O1 compiles them in two
# thirds of -O3's time (docs/development.md, "Build and test times"). A
# Debug build (the sanitizers') keeps -O0.
set(PRECON_TEST_OPTIMIZATION $<$<NOT:$<CONFIG:Debug>>:-O1>)
# ... and at -O0 for the programs marked UNOPTIMIZED: those whose time is
# the processes they start or the libraries they call, measured (stop 51):
# -O0 compiles them in 50-75% of -O1's time, and runs them within a
# second or two of it (-O0 would cost precon_tools_tests 20 CPU-seconds
# more in its oracles than it saves, precon_tools_cli_tests and
# precon_io_tests about as much as it saves).
set(PRECON_TEST_UNOPTIMIZED $<$<NOT:$<CONFIG:Debug>>:-O0>)

# Each test program's sources compile as one unity batch (0: all of them),
# not in batches of eight: what a batch costs is mostly what every batch
# compiles again (GoogleTest's, RapidCheck's and the library headers' inline
# code), so one batch instead of five saves about a third of a program's
# compiling (docs/development.md, "Build and test times"). The sources of a
# test program must therefore keep their internal names apart.
set(PRECON_TEST_UNITY_BATCH_SIZE 0)

# What every test program shares (tests/test_support.hpp): the core, and the
# task files it reads the examples from (formats).
add_library(precon_test_support STATIC test_support.cpp)
target_compile_options(precon_test_support PRIVATE ${PRECON_TEST_OPTIMIZATION})
target_include_directories(precon_test_support PUBLIC ${PROJECT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(precon_test_support PUBLIC precon_formats GTest::gtest)
target_compile_definitions(precon_test_support PUBLIC PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every test has a timeout (docs/development.md, "Tests"): a hang fails that
# test after PRECON_TEST_TIMEOUT seconds instead of running until CI's limit.
# Tests assert behavior, never seconds; this only bounds a hang, generously.
set(PRECON_TEST_TIMEOUT 300)

# Labels (one a test; `ctest -L`/`-LE` take a regular expression): `unit`,
# `script`, and `slow.<kind>` (`slow.browser`, `slow.packaging`,
# `slow.python`, `slow.soak`, `slow.faults`, `slow.bench`), which `make test-fast` and CI's
# sanitizer pass leave out with `-LE slow` (docs/development.md, "Tests").
#
# precon_test(NAME SOURCES... LINK TARGET [LIBS libs...] [LABEL label]
# [RUNS_CLI]): a GoogleTest program, its tests registered with ctest. LINK is
# the narrowest library that covers it (precon_core, precon_formats,
# precon_present, precon_serve or precon_tools), so that a test of a lower
# layer that reaches up fails to link
# (docs/development.md). RUNS_CLI: it runs the precon program as a process
# (PRECON_BINARY). UNOPTIMIZED: its own sources at -O0 (above). LABEL: the
# label of all its tests (default `unit`).
# PRECON_BUILD_SLOW_TESTS=OFF leaves out the programs whose tests are all
# labelled slow (browser, soak, fault injection), for a build that runs
# `-LE slow`: the asan preset (scripts/sanitizers.sh), which would otherwise
# compile and link four sanitized programs for nothing.
option(PRECON_BUILD_SLOW_TESTS "Build the test programs labelled slow.*" ON)
function(precon_test name)
  cmake_parse_arguments(T "RUNS_CLI;UNOPTIMIZED" "LINK;LABEL" "LIBS" ${ARGN})
  if(T_LABEL MATCHES "^slow" AND NOT PRECON_BUILD_SLOW_TESTS)
    return()
  endif()
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  if(T_UNOPTIMIZED)
    target_compile_options(${name} PRIVATE ${PRECON_TEST_UNOPTIMIZED})
  else()
    target_compile_options(${name} PRIVATE ${PRECON_TEST_OPTIMIZATION})
  endif()
  set_target_properties(${name} PROPERTIES UNITY_BUILD_BATCH_SIZE ${PRECON_TEST_UNITY_BATCH_SIZE})
  target_link_libraries(${name} PRIVATE ${T_LINK} precon_test_support GTest::gtest_main
                        ${T_LIBS})
  if(T_RUNS_CLI)
    target_compile_definitions(${name} PRIVATE PRECON_BINARY="$<TARGET_FILE:precon_cli>")
    add_dependencies(${name} precon_cli)
  endif()
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS ${T_LABEL})
endfunction()

# The core layers (util, task, learn, exec): no file format beyond task
# files, no JSON.
precon_test(precon_core_tests
  amount_test.cpp
  decompose_test.cpp
  demonstration_test.cpp
  errors_test.cpp
  policy_cursor_test.cpp
  precondition_graph_test.cpp
  session_test.cpp
  task_io_test.cpp
  markup_test.cpp
  utf8_test.cpp
  evaluate_test.cpp
  order_evidence_test.cpp
  # Issue 36: the next step's arguments, "every toy" in a new world, behavior
  # choices by the world, and check's argument problems (exec/parameters.hpp);
  # parameters, choices by the world's state and "all of them", learned
  # (learn/parameters.hpp): the thesis's sentences, hidden rules; the
  # category search (learn/category_search.hpp): random universes and hidden
  # categories, consistent always, exact where determined.
  parameters_exec_test.cpp
  parameters_learn_test.cpp
  category_search_test.cpp
  LINK precon_core LIBS rapidcheck UNOPTIMIZED)
# task_io_test checks a private header of the util layer against its oracle.
target_include_directories(precon_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

# The formats and present layers: explain, check and task-graph output, DOT
# read back by Graphviz.
precon_test(precon_io_tests
  check_test.cpp
  constraints_test.cpp
  dot_test.cpp
  explain_repeats_test.cpp
  generalize_test.cpp
  visual_support.cpp
  # Graph labels over random IDs, and the legend of `graph --format svg`.
  graph_labels_test.cpp
  LINK precon_present LIBS rapidcheck yaml-cpp RUNS_CLI)

# Unit, scenario and property tests that use the tools layer (the thesis
# scenarios' expectations, the task generator, the kitchen, the report).
precon_test(precon_tools_tests
  check_oracle.cpp
  check_stream_test.cpp
  constraints_counts_test.cpp
  constraints_oracle.cpp
  constraints_property_test.cpp
  evidence_test.cpp
  event_log_test.cpp
  generate_test.cpp
  incremental_property_test.cpp
  json_reader_property_test.cpp
  kitchen_test.cpp
  model_io_test.cpp
  model_load_property_test.cpp
  model_statistics_test.cpp
  normalize_test.cpp
  prefix_index_test.cpp
  property_test.cpp
  report_test.cpp
  scenario_test.cpp
  segment_test.cpp
  serve_test.cpp
  serve_ask_test.cpp
  step_reader_test.cpp
  told_test.cpp
  track_gen_test.cpp
  visual_support.cpp
  # Issue 36: the serve protocol with steps' arguments and a world (observe).
  serve_parameters_test.cpp
  # Generalize's planner against its property (speed and the same plans).
  generalize_speed_property_test.cpp
  # Issue 34: relevance judges a choice's options together; habits agree
  # with fixed positions and say why they are weak.
  choice_relevance_test.cpp
  # Issue 31: "Are L and M alternatives?", told alternatives and
  # not_alternatives.
  alternatives_test.cpp
  # Issue 36, stop 44: learn_parameters over numbered worlds learns what the
  # learner of maps of strings learned (kept as the reference of the test).
  parameters_speed_test.cpp
  parameters_reference.cpp
  # Sharded learning (src/learn/shard.hpp) equals learning at once.
  shard_learn_property_test.cpp
  # One case order for every log reader, case IDs kept; behaviors by name in
  # serve and check JSON (issue 33).
  case_ids_test.cpp
  behavior_names_test.cpp
  LINK precon_tools LIBS rapidcheck yaml-cpp)
# The report in headless Chromium: one scenario's DOM, a screenshot, a PDF.
precon_test(precon_report_browser_tests report_browser_test.cpp visual_support.cpp
  LINK precon_tools LABEL slow.browser)
target_compile_options(precon_tools_tests PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-pedantic -Wno-conversion -Wno-old-style-cast>)
# The tools layer through the command line as well: what the outputs say
# (issue 34, "Confusing": words, the report, a model with nothing left, the
# task graph's font); issue 36's check --file and logs with arguments and
# states, eval's predictions of the held-out choices (against an oracle of
# the generator's hidden rules), `precon generate --parameters` against an
# oracle of its hidden rules, merging, adding to and the binary model file
# of parameterized models with their report and graphs, sessions with a
# world (exec/session.hpp; run --helper, run --format, interactive); the
# compact binary format of pickles and precon.dask's rounds
# (src/formats/binary/: round trips, earlier builds' pickles, corruption).
precon_test(precon_tools_cli_tests
  wording_test.cpp
  parameters_check_eval_test.cpp
  parameters_generate_test.cpp
  parameters_models_test.cpp
  parameters_report_test.cpp
  session_world_test.cpp
  session_world_cli_test.cpp
  binary_format_test.cpp
  model_binary_file_test.cpp
  LINK precon_tools LIBS rapidcheck yaml-cpp RUNS_CLI)
# Event logs in (issue 18, "Import"): XES, CSV, interval annotations, the
# activity-name mapping, through the library and the command line; precon
# ask's told facts written into a task file's text, and the terminal; the
# plain demonstrations list read without yaml-cpp (and a model file's, with
# its cache of steps); the notation of
# parameters, objects and states in every reader and writer, and their
# exports (issue 36).
precon_test(precon_formats_tests
  log_import_test.cpp
  log_import_property_test.cpp
  xes_behavior_test.cpp
  xes_wellformed_property_test.cpp
  csv_stream_test.cpp
  told_writer_test.cpp
  plain_demonstrations_test.cpp
  model_step_cache_test.cpp
  parameters_format_test.cpp
  ask_cli_test.cpp
  parameters_export_test.cpp
  LINK precon_formats LIBS rapidcheck ZLIB::ZLIB RUNS_CLI UNOPTIMIZED)

# The command-line program, run as a separate process: outputs, exit codes,
# explain/check/compare; exports (XES, CSV, Declare, BehaviorTree.CPP)
# validated with xmllint and read back (issue 18); issue 36's thesis
# Chapter 5 sentences (examples/future-work/) learned as they say and
# executed in random new scenes, and the CLI's parameters (explain, run
# --world, check, the model file).
precon_test(precon_cli_tests
  cli_test.cpp
  export_test.cpp
  export_property_test.cpp
  future_work_test.cpp
  parameters_cli_test.cpp
  LINK precon_present LIBS rapidcheck RUNS_CLI UNOPTIMIZED)
# The program as a process, through the core alone: what it says when used a
# little wrong (issue 34, "Confusing"), the catalogue of bad inputs
# (tests/data/bad/cases.yaml), explain, eval, graph pictures, scale,
# sensing.
precon_test(precon_cli_core_tests
  cli_messages_test.cpp
  bad_input_test.cpp
  explain_cli_test.cpp
  eval_cli_test.cpp
  graph_render_test.cpp
  visual_support.cpp
  scale_cli_test.cpp
  sensing_cli_test.cpp
  LINK precon_core LIBS yaml-cpp RUNS_CLI UNOPTIMIZED)
# serve and interactive, over pipes and a pseudo-terminal.
# Bounded cost and consistent input rules (issue 20, items 6-9, 13, 14).
precon_test(precon_bounded_tests input_rules_test.cpp long_repeat_test.cpp
  serve_rollback_test.cpp serve_stream_test.cpp
  LINK precon_tools LIBS rapidcheck pthread RUNS_CLI UNOPTIMIZED)
# input_rules_test checks the alias budget of a private header of util.
target_include_directories(precon_bounded_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

precon_test(precon_serve_process_tests serve_process_test.cpp interactive_test.cpp
  serve_robustness_test.cpp LINK precon_tools LIBS util pthread RUNS_CLI UNOPTIMIZED)
# 100,000 requests with flat memory.
precon_test(precon_soak_tests serve_soak_test.cpp LINK precon_core LIBS pthread
  LABEL slow.soak RUNS_CLI)

# `precon web` over HTTP on 127.0.0.1 (issue 19), with cpp-httplib's client
# (built with the library's options, as web_server.cpp is); its session log
# under the fault shim, and its limits (issue 35).
precon_test(precon_web_tests web_api_test.cpp learned_task_test.cpp web_log_test.cpp
  web_limits_test.cpp web_parameters_test.cpp
  LINK precon_tools LIBS rapidcheck ${PRECON_HTTPLIB_LIBRARY} pthread RUNS_CLI UNOPTIMIZED)
target_compile_definitions(precon_web_tests PRIVATE ${PRECON_HTTPLIB_DEFINITIONS})
target_include_directories(precon_web_tests SYSTEM PRIVATE ${PRECON_HTTPLIB_INCLUDE_DIR})
# 64 slow connections, 64 event streams and 2,000 malformed requests at once
# (issue 35): every normal request answered, memory flat.
precon_test(precon_web_soak_tests web_soak_test.cpp LINK precon_tools LIBS pthread
  LABEL slow.soak RUNS_CLI)

# Files written safely (issue 20, items 1-5, 10, 12; docs/robustness.md,
# "Files"): special targets, locks, limits, and with a preloaded shim that
# fails the n-th write, fsync, close, rename or creation (or slows writes
# down), fault injection, kills during a write and concurrent writers.
add_library(precon_fault_shim MODULE fault_injection/fault_shim.cpp)
set_target_properties(precon_fault_shim PROPERTIES PREFIX "")
target_link_libraries(precon_fault_shim PRIVATE ${CMAKE_DL_LIBS})
precon_test(precon_file_safety_tests file_safety_test.cpp concurrent_add_test.cpp
  LINK precon_core LIBS pthread RUNS_CLI UNOPTIMIZED)
# Every failed call and kills at random moments, for every writing command:
# hundreds of runs of the program (label `slow`; skipped under the
# sanitizers, whose runtime must be loaded before the shim).
precon_test(precon_fault_tests fault_injection_test.cpp kill_during_write_test.cpp
  LINK precon_core LIBS pthread LABEL slow.faults RUNS_CLI)
foreach(t precon_file_safety_tests precon_fault_tests precon_web_tests)
  if(NOT TARGET ${t})
    continue()
  endif()
  target_compile_definitions(${t} PRIVATE PRECON_FAULT_SHIM="$<TARGET_FILE:precon_fault_shim>")
  add_dependencies(${t} precon_fault_shim)
endforeach()

# The layers: no file includes a layer above its own (scripts/check_layers.sh),
# and the check itself fails on a wrong include.
add_test(NAME layers.CheckPasses
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layers.CheckFailsOnAnIncludeThatClimbs
         COMMAND ${PROJECT_SOURCE_DIR}/tests/packaging/check_layers_test.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.CheckPasses layers.CheckFailsOnAnIncludeThatClimbs PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS script)

# Packaging: install, then build a small program against the installed tree
# (find_package and pkg-config), and against the source tree (add_subdirectory).
if(PRECON_TEST_PACKAGING)
  add_test(NAME packaging.InstalledFindPackageAndPkgConfig
           COMMAND ${PROJECT_SOURCE_DIR}/tests/packaging/installed_test.sh
                   ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER})
  # The add_subdirectory test compiles precon's libraries again, unoptimized:
  # with clang where there is one (CI's machine has it), in about half of
  # g++'s CPU time (61 against 109 CPU-seconds; docs/development.md, "Build
  # and test times"). What it checks, the targets add_subdirectory defines
  # and what they link, does not depend on the compiler.
  find_program(PRECON_SUBDIRECTORY_CXX NAMES clang++ NO_CACHE)
  if(NOT PRECON_SUBDIRECTORY_CXX)
    set(PRECON_SUBDIRECTORY_CXX ${CMAKE_CXX_COMPILER})
  endif()
  add_test(NAME packaging.AddSubdirectory
           COMMAND ${PROJECT_SOURCE_DIR}/tests/packaging/subdirectory_test.sh
                   ${PROJECT_SOURCE_DIR} ${PRECON_SUBDIRECTORY_CXX})
  # COST (seconds, 2 cores): on a fresh build directory, which has no record
  # of the tests' times, ctest starts the longest tests first instead of
  # leaving them to run alone at the end (docs/development.md, "CI times").
  set_tests_properties(packaging.InstalledFindPackageAndPkgConfig packaging.AddSubdirectory
                       PROPERTIES TIMEOUT 900 LABELS slow.packaging COST 50)
endif()

# The CaptainCook4D benchmark (scripts/captaincook_bench.py, standard-library
# Python): --short runs one recipe through precon in a few seconds; the script's
# own tests check that its baselines reproduce the README's figures on the full
# data (bench/data/captaincook4d-dev), the task conversion and the exit codes.
add_test(NAME captaincook.ShortBenchmark
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/captaincook_bench.py
                 --precon $<TARGET_FILE:precon_cli> --short)
add_test(NAME captaincook.ScriptTests
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/captaincook_bench_test.py
                 $<TARGET_FILE:precon_cli>)
set_tests_properties(captaincook.ScriptTests PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS script)
# The short benchmark measures (the figures of the script's --short run); the
# sanitizer pass leaves it out as it does the other slow tests: the same
# commands on the same data run under it in captaincook.ScriptTests.
set_tests_properties(captaincook.ShortBenchmark PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS slow.bench)

# The docs' commands (issue 20, item 21): docs/cli.md's synopsis has every flag
# of every command; every runnable command shown in README.md and docs/ exits
# 0; shown output (README's run, the serve transcript) is what precon prints.
add_test(NAME docs.CommandsShownRunAsShown
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/docs_commands_test.py
                 $<TARGET_FILE:precon_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.CommandsShownRunAsShown PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS script)

# The Python module (python/, docs/python.md): its pytest suite, against the
# build tree's package, with the system interpreter that has the Debian
# packages. No bytecode or cache is written into the source tree.
if(PRECON_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${PRECON_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python)
  # 1.5 minutes on a quiet machine, 3.5 at load average 13 (its stubtest
  # and pip install runs are the slow ones).
  set_tests_properties(python.pytest PROPERTIES
    TIMEOUT 600
    LABELS slow.python
    COST 35
    ENVIRONMENT "PYTHONPATH=${PRECON_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;PRECON_BINARY=$<TARGET_FILE:precon_cli>;PRECON_BUILD_DIR=${PROJECT_BINARY_DIR};PRECON_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # ctest builds nothing: `make test` builds every target first.
endif()

# The progress line (docs/cli.md#progress): on a pseudo-terminal, not on a pipe
# or with --quiet; standard output the same either way.
add_test(NAME progress.OnATerminalOnly
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/progress_test.py
                 $<TARGET_FILE:precon_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(progress.OnATerminalOnly PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS script)

# scripts/batched_ctest.py (the sanitizer pass's runner): a fake test program
# that passes, fails, skips, crashes, hangs and fails at exit gets ctest's
# verdicts.
add_test(NAME scripts.BatchedCtestGivesCtestsVerdicts
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/batched_ctest_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.BatchedCtestGivesCtestsVerdicts PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS script)

# `precon web`'s page in headless Chromium (issue 19; tests/web/browser_test.mjs,
# playwright-core from tests/web/package-lock.json, installed by
# `scripts/setup.sh test`; Node 18 or later, so Debian 12's nodejs; the node
# found here, or -DPRECON_NODE=PATH). Screenshots go to web-artifacts/ in the
# build tree.
# Without node or chromium the test is still there, and fails saying so: CI
# installs both, so a missing one is a broken setup, not a skip.
find_program(PRECON_NODE node)
find_program(PRECON_CHROMIUM chromium)
if(PRECON_NODE AND PRECON_CHROMIUM)
  add_test(NAME web.BrowserTest
           COMMAND ${PRECON_NODE} ${PROJECT_SOURCE_DIR}/tests/web/browser_test.mjs
                   --precon $<TARGET_FILE:precon_cli> --root ${PROJECT_SOURCE_DIR}
                   --artifacts ${PROJECT_BINARY_DIR}/web-artifacts --chromium ${PRECON_CHROMIUM})
else()
  add_test(NAME web.BrowserTest
           COMMAND sh -c "echo 'web.BrowserTest: needs node and chromium (node: ${PRECON_NODE}, chromium: ${PRECON_CHROMIUM}); scripts/setup.sh test installs them' >&2; exit 1")
endif()
set_tests_properties(web.BrowserTest PROPERTIES TIMEOUT 300 LABELS slow.browser COST 65)
# scripts/setup.sh's check of node and chromium, with fakes of both, and the
# pinned playwright-core's Node agreeing with it and with Debian 12's (issue 34).
add_test(NAME web.SetupChecksNodeAndChromium
         COMMAND ${PROJECT_SOURCE_DIR}/tests/packaging/setup_versions_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(web.SetupChecksNodeAndChromium PROPERTIES
                     TIMEOUT ${PRECON_TEST_TIMEOUT} LABELS script)
