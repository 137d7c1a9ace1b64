# A program that uses precon as an embedder would: found installed
# (find_package) or built from its source tree (add_subdirectory), chosen by
# PRECON_SOURCE_DIR. tests/packaging/*_test.sh build and run it.
cmake_minimum_required(VERSION 3.20)
project(precon_consumer LANGUAGES CXX)

if(PRECON_SOURCE_DIR)
  add_subdirectory(${PRECON_SOURCE_DIR} precon)
else()
  find_package(precon 0.1 REQUIRED)
endif()

# Everything an embedder links: core + io, through the umbrella header.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE precon::precon)

# A robot controller that needs no file format: the core library alone.
add_executable(core_consumer core_main.cpp)
target_link_libraries(core_consumer PRIVATE precon::precon_core)
