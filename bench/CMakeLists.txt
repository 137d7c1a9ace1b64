# The benchmarks are not part of `all`: `make test` does not run them, and
# compiling them was a twentieth of its build (docs/development.md, "Build
# and test times"). `precon_benchmarks` builds every one of them: `make bench`
# and `make bench-smoke` (CI's last stage, which keeps them all compiling).
add_custom_target(precon_benchmarks)
function(precon_benchmark name)
  add_executable(${name} EXCLUDE_FROM_ALL ${ARGN})
  add_dependencies(precon_benchmarks ${name})
endfunction()

precon_benchmark(precon_bench bench_main.cpp)
target_include_directories(precon_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(precon_bench PRIVATE precon::precon_formats benchmark::benchmark benchmark::benchmark_main)

# Step error rate of segmentation under noise (docs/sensing.md).
precon_benchmark(precon_segment_bench segment_bench.cpp)
target_include_directories(precon_segment_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(precon_segment_bench PRIVATE PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(precon_segment_bench PRIVATE precon::precon_tools benchmark::benchmark benchmark::benchmark_main)

# At scale (docs/performance.md): PRECON_BENCH_SCALE=quick|full.
precon_benchmark(precon_scale_bench scale_bench.cpp)
target_include_directories(precon_scale_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(precon_scale_bench PRIVATE precon::precon_tools benchmark::benchmark)

# Event log readers (docs/performance.md, "Event logs"): CSV and XES throughput,
# and --read-peak for the peak memory of reading one file.
precon_benchmark(precon_log_import_bench log_import_bench.cpp)
target_include_directories(precon_log_import_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(precon_log_import_bench PRIVATE precon::precon_formats ZLIB::ZLIB benchmark::benchmark)

# `precon web`'s server side on 100,000 demonstrations (docs/performance.md,
# "precon web"), with cpp-httplib's client built as web_server.cpp is.
precon_benchmark(precon_web_bench web_bench.cpp)
target_include_directories(precon_web_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_include_directories(precon_web_bench SYSTEM PRIVATE ${PRECON_HTTPLIB_INCLUDE_DIR})
target_compile_definitions(precon_web_bench PRIVATE ${PRECON_HTTPLIB_DEFINITIONS})
target_link_libraries(precon_web_bench PRIVATE precon::precon_tools ${PRECON_HTTPLIB_LIBRARY}
  benchmark::benchmark pthread)

# Reading a model file against learning its log (docs/formats.md, "Model file").
precon_benchmark(precon_model_file_bench model_file_bench.cpp)
target_include_directories(precon_model_file_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(precon_model_file_bench PRIVATE precon::precon_tools benchmark::benchmark benchmark::benchmark_main)

# Issue 36 (docs/learning.md, "Parameters: how many demonstrations"): the
# hidden rules of `precon generate --parameters` tasks learned exactly, per
# number of demonstrations (--accuracy), and learning's speed per event with
# and without arguments; PRECON_BENCH_SCALE=quick|full.
precon_benchmark(precon_parameters_bench parameters_bench.cpp)
target_include_directories(precon_parameters_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(precon_parameters_bench PRIVATE precon::precon_tools benchmark::benchmark)
