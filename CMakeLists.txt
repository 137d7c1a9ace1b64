cmake_minimum_required(VERSION 3.20)
project(precon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Learning to generalize from demonstrations: precondition graphs")

# Tests, benchmarks and examples build only when precon is the project being
# built, not when another project includes it with add_subdirectory (the
# pattern of {fmt} and CLI11).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PRECON_TOP_LEVEL ON)
else()
  set(PRECON_TOP_LEVEL OFF)
endif()
option(PRECON_BUILD_CLI "Build the precon program" ${PRECON_TOP_LEVEL})
option(PRECON_BUILD_TESTS "Build the tests" ${PRECON_TOP_LEVEL})
option(PRECON_BUILD_BENCH "Build the benchmarks" ${PRECON_TOP_LEVEL})
option(PRECON_BUILD_EXAMPLES "Build the examples" ${PRECON_TOP_LEVEL})
option(PRECON_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
option(PRECON_INSTALL "Generate the install rules" ${PRECON_TOP_LEVEL})
# The tools library (web server, report, simulation, generators) serves the
# program, the tests and the benchmarks; an embedder does not build it (nor
# need cpp-httplib) unless asked.
option(PRECON_BUILD_TOOLS "Build the tools library (the program, the tests and the benchmarks need it)"
       ${PRECON_TOP_LEVEL})
if(PRECON_BUILD_CLI OR PRECON_BUILD_TESTS OR PRECON_BUILD_BENCH)
  set(PRECON_BUILD_TOOLS ON)
endif()
# The Python module (python/, docs/python.md). AUTO builds it with the tests
# (so `make test` runs its pytest suite; a tree first made by `make demo`
# gets it when `make test` turns the tests on); ON builds it without them.
# Either way pybind11 and the interpreter's headers must be there: a clear
# configure error, not a silently missing module.
set(PRECON_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO (with the tests), ON, OFF")
set_property(CACHE PRECON_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(PRECON_BUILD_PYTHON STREQUAL "AUTO")
  set(PRECON_PYTHON ${PRECON_BUILD_TESTS})
else()
  set(PRECON_PYTHON ${PRECON_BUILD_PYTHON})
endif()
# The tests that install precon and build projects against it (find_package,
# pkg-config, add_subdirectory): slow, and about packaging, so the sanitizer
# and clang presets leave them out.
option(PRECON_TEST_PACKAGING "Test the installed and embedded package" ON)

if(PRECON_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  # Unity builds: each target's sources compiled in batches of eight, so that
  # the heavy headers (CLI11, GoogleTest, RapidCheck, nlohmann) are parsed and
  # their inline code generated once per batch, not once per file: a fresh
  # build in a third of the time (docs/development.md, "Build and test
  # times"). Every source must therefore keep its internal names apart from
  # the other sources' of its target. OFF compiles file by file.
  option(PRECON_UNITY_BUILD "Compile each target's sources in batches" ON)
  set(CMAKE_UNITY_BUILD ${PRECON_UNITY_BUILD})
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
  # Reuse compiled objects across build directories when ccache is there.
  find_program(PRECON_CCACHE ccache)
  if(PRECON_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${PRECON_CCACHE})
  endif()
endif()

include(GNUInstallDirs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Event logs: XES read as a stream (its own XML tokenizer), .xes.gz inflated
# as it is read (zlib).
find_package(ZLIB REQUIRED)

# Warnings as a private interface target: they apply to precon's own code only.
add_library(precon_warnings INTERFACE)
target_compile_options(precon_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast>
  # GCC 12 reports false -Wrestrict warnings inside std::string (GCC bug 105329).
  # -Wsubobject-linkage fires on a class of one .cpp with a member of that
  # file's anonymous namespace once the .cpp is included in a unity batch
  # (GCC treats an included file as a header); it means nothing there.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wno-subobject-linkage>)

# The version, written once (project(VERSION) above).
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/precon/version.hpp @ONLY)

# precon_library(TARGET SOURCES...): one library of the layers (docs/development.md).
function(precon_library target)
  add_library(${target} ${ARGN})
  add_library(precon::${target} ALIAS ${target})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:precon_warnings>)
  # The fuzz targets steer by the libraries' coverage; the programs and tests
  # of the same tree link them too (the sanitizer runtime has the hooks).
  if(PRECON_BUILD_FUZZERS)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# The libraries follow the layers (docs/development.md, "Layers and
# targets"). precon_core: util, task, learn, exec: everything a robot
# controller needs to learn demonstrations given in step notation and execute
# or check them. It has no dependency but the system's threads (a large
# prefix index is built by two).
find_package(Threads REQUIRED)
precon_library(precon_core
  src/util/error.cpp
  src/util/files.cpp
  src/util/line_reader.cpp
  src/util/huge_pages.cpp
  src/util/process.cpp
  src/util/strings.cpp
  src/util/text_checks.cpp
  src/util/markup.cpp
  src/util/utf8.cpp
  src/task/amount.cpp
  src/task/catalogue.cpp
  src/task/decompose.cpp
  src/task/demonstration.cpp
  src/task/event_log.cpp
  src/task/parameters.cpp
  src/task/scene.cpp
  src/task/segment.cpp
  src/task/task.cpp
  src/task/told.cpp
  src/learn/category_search.cpp
  src/learn/constraints.cpp
  src/learn/questions.cpp
  src/learn/merge.cpp
  src/learn/model.cpp
  src/learn/normalize.cpp
  src/learn/order_evidence.cpp
  src/learn/parameters.cpp
  src/learn/precondition_graph.cpp
  src/learn/prefix_index.cpp
  src/learn/shard.cpp
  src/learn/shard_order.cpp
  src/learn/unit_log.cpp
  src/exec/check.cpp
  src/exec/evaluate.cpp
  src/exec/evaluate_parameters.cpp
  src/exec/generalize_policy.cpp
  src/exec/learned_task.cpp
  src/exec/mode.cpp
  src/exec/parameters.cpp
  src/exec/policy.cpp
  src/exec/policy_factory.cpp
  src/exec/run.cpp
  src/exec/session.cpp
  src/exec/step_reader.cpp
  src/exec/tie_break.cpp
)
target_link_libraries(precon_core PRIVATE Threads::Threads)

# formats: one folder per file format, reader and writer together (task
# files, model files, XES, CSV, interval annotations, Declare,
# BehaviorTree.CPP, DOT, task graphs, JSON forms).
precon_library(precon_formats
  src/formats/binary/binary.cpp
  src/formats/btcpp/btcpp.cpp
  src/formats/csv/csv_log.cpp
  src/formats/csv/csv_writer.cpp
  src/formats/declare/declare.cpp
  src/formats/dot/dot.cpp
  src/formats/event_log/activity_names.cpp
  src/formats/event_log/event_log.cpp
  src/formats/event_log/log_export.cpp
  src/formats/intervals/intervals.cpp
  src/formats/json/json.cpp
  src/formats/model_file/model_file.cpp
  src/formats/model_file/model_reader.cpp
  src/formats/json/json_reader.cpp
  src/formats/source.cpp
  src/formats/task_file/plain_demonstrations.cpp
  src/formats/task_file/scene_file.cpp
  src/formats/task_file/task_file.cpp
  src/formats/task_file/told_writer.cpp
  src/formats/task_file/yaml_checks.cpp
  src/formats/task_graph/task_graph.cpp
  src/formats/world/world_file.cpp
  src/formats/xes/xes_reader.cpp
  src/formats/xes/xes_writer.cpp
)
# Threads: a large model file's demonstrations are read in two parts at once.
target_link_libraries(precon_formats PUBLIC precon_core
  PRIVATE yaml-cpp ZLIB::ZLIB nlohmann_json::nlohmann_json Threads::Threads)

# present: for people (explain, describe, check and eval output, the graphs
# of `precon graph`, the HTML report). Its public headers give JSON.
precon_library(precon_present
  src/present/check_output.cpp
  src/present/check_stream.cpp
  src/present/describe.cpp
  src/present/eval_output.cpp
  src/present/explain.cpp
  src/present/parameters_json.cpp
  src/present/questions.cpp
  src/present/graph_formats.cpp
  src/present/report.cpp
)
target_link_libraries(precon_present PUBLIC precon_formats nlohmann_json::nlohmann_json)

if(PRECON_BUILD_TOOLS)
  # serve: the JSON-lines protocol of `precon serve` and the web server of
  # `precon web`, with its page (web/page/index.html) embedded.
  set(PRECON_WEB_PAGE ${PROJECT_SOURCE_DIR}/web/page/index.html)
  set(PRECON_WEB_PAGE_CPP ${PROJECT_BINARY_DIR}/web_page.cpp)
  add_custom_command(
    OUTPUT ${PRECON_WEB_PAGE_CPP}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${PRECON_WEB_PAGE} -DOUTPUT=${PRECON_WEB_PAGE_CPP}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_page.cmake
    DEPENDS ${PRECON_WEB_PAGE} ${PROJECT_SOURCE_DIR}/cmake/embed_page.cmake
    COMMENT "Embedding the web page"
    VERBATIM)
  precon_library(precon_serve
    src/serve/protocol.cpp
    src/serve/serve_ask.cpp
    src/serve/serve_check.cpp
    src/serve/serve_sensing.cpp
    src/serve/serve_undo.cpp
    src/serve/serve_world.cpp
    src/serve/web_http.cpp
    src/serve/web_log.cpp
    src/serve/web_server.cpp
    src/serve/web_views.cpp
    ${PRECON_WEB_PAGE_CPP}
  )
  target_link_libraries(precon_serve PUBLIC precon_present)
  # cpp-httplib (Debian's libcpp-httplib-dev, a compiled library) for `precon
  # web`: private to web_server.cpp and web_http.cpp. Its header must see
  # the options the library was built with (pkg-config's Cflags), or the
  # classes differ.
  find_path(PRECON_HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
  find_library(PRECON_HTTPLIB_LIBRARY cpp-httplib REQUIRED)
  set(PRECON_HTTPLIB_DEFINITIONS
    CPPHTTPLIB_OPENSSL_SUPPORT CPPHTTPLIB_ZLIB_SUPPORT CPPHTTPLIB_BROTLI_SUPPORT)
  set_source_files_properties(src/serve/web_server.cpp src/serve/web_http.cpp PROPERTIES
    COMPILE_DEFINITIONS "${PRECON_HTTPLIB_DEFINITIONS}")
  target_include_directories(precon_serve SYSTEM PRIVATE ${PRECON_HTTPLIB_INCLUDE_DIR})
  target_link_libraries(precon_serve PRIVATE ${PRECON_HTTPLIB_LIBRARY}
    $<BUILD_INTERFACE:Threads::Threads>)

  # tools: what the program, the tests and the benchmarks build on: the
  # simulated kitchen, the task and track generators, the thesis scenarios.
  precon_library(precon_tools
    src/tools/generate.cpp
    src/tools/generate_parameters.cpp
    src/tools/kitchen.cpp
    src/tools/thesis.cpp
    src/tools/track_gen.cpp
  )
  target_link_libraries(precon_tools PUBLIC precon_serve PRIVATE yaml-cpp)
endif()

# What an embedder links: the public API (precon/precon.hpp).
add_library(precon INTERFACE)
add_library(precon::precon ALIAS precon)
target_link_libraries(precon INTERFACE precon_core precon_formats precon_present)
# The Python module is a shared object: the static libraries it links must be
# position-independent.
if(PRECON_PYTHON)
  set_target_properties(precon_core precon_formats precon_present PROPERTIES
                        POSITION_INDEPENDENT_CODE ON)
endif()

if(PRECON_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/precon)
endif()
if(PRECON_PYTHON)
  add_subdirectory(python)
endif()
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
if(PRECON_BUILD_EXAMPLES)
  add_executable(session_example examples/session_example.cpp)
  set_target_properties(session_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  target_link_libraries(session_example PRIVATE precon::precon)
endif()

if(PRECON_INSTALL)
  include(CMakePackageConfigHelpers)
  set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/precon)
  # The public API's libraries. serve and tools belong to the program: their
  # headers are private, so they are not installed.
  install(TARGETS precon_core precon_formats precon_present precon EXPORT preconTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/precon DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${PROJECT_BINARY_DIR}/include/precon/version.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/precon)
  install(EXPORT preconTargets NAMESPACE precon:: DESTINATION ${config_dir})
  configure_package_config_file(cmake/preconConfig.cmake.in
    ${PROJECT_BINARY_DIR}/preconConfig.cmake INSTALL_DESTINATION ${config_dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/preconConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/preconConfig.cmake
                ${PROJECT_BINARY_DIR}/preconConfigVersion.cmake
          DESTINATION ${config_dir})
  # pkg-config: static libraries need their dependencies on every link line.
  if(BUILD_SHARED_LIBS)
    set(PRECON_PC_REQUIRES "nlohmann_json >= 3")
    set(PRECON_PC_REQUIRES_PRIVATE "yaml-cpp, zlib")
    set(PRECON_PC_THREADS "")
  else()
    set(PRECON_PC_REQUIRES "nlohmann_json >= 3, yaml-cpp, zlib")
    set(PRECON_PC_REQUIRES_PRIVATE "")
    set(PRECON_PC_THREADS " -pthread")  # the formats library's threads
  endif()
  file(RELATIVE_PATH PRECON_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" PRECON_PC_TO_PREFIX "${PRECON_PC_TO_PREFIX}")
  configure_file(cmake/precon.pc.in ${PROJECT_BINARY_DIR}/precon.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/precon.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  if(PRECON_BUILD_CLI)
    install(TARGETS precon_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/precon)
endif()
