add_executable(precon_bench bench_main.cpp)
target_include_directories(precon_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(precon_bench PRIVATE precon::precon benchmark::benchmark benchmark::benchmark_main)
