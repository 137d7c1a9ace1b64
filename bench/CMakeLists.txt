add_executable(precon_bench bench_main.cpp)
target_include_directories(precon_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_bench PRIVATE precon::precon_core benchmark::benchmark benchmark::benchmark_main)

# Step error rate of segmentation under noise (docs/sensing.md).
add_executable(precon_segment_bench segment_bench.cpp)
target_include_directories(precon_segment_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(precon_segment_bench PRIVATE PRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(precon_segment_bench PRIVATE precon::precon_tools benchmark::benchmark benchmark::benchmark_main)

# At scale (docs/performance.md): PRECON_BENCH_SCALE=quick|full.
add_executable(precon_scale_bench scale_bench.cpp)
target_include_directories(precon_scale_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_scale_bench PRIVATE precon::precon_tools benchmark::benchmark)
