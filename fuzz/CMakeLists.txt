# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz
# Run: build-fuzz/fuzz/fuzz_task fuzz/corpus/task -max_total_time=600
foreach(target fuzz_steps fuzz_task fuzz_model fuzz_serve fuzz_xes fuzz_csv fuzz_intervals
               fuzz_binary)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE precon::precon)
  if(target STREQUAL fuzz_serve)
    target_link_libraries(${target} PRIVATE precon_serve)
  endif()
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
