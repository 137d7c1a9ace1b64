# The Python module `precon` (docs/python.md): the C++ library through
# pybind11, for the system interpreter. The build tree's python/ folder is an
# importable package folder:
#   PYTHONPATH=build/python /usr/bin/python3 -c "import precon"
#
# The interpreter is named, not found first on PATH: on some machines another
# python3 comes first, without the Debian packages (pandas, dask) the module
# and its tests use.
set(PRECON_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "The Python interpreter the module is built for (and its tests run with)")
set(Python_EXECUTABLE ${PRECON_PYTHON_EXECUTABLE})
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(FATAL_ERROR
    "PRECON_BUILD_PYTHON: no Python headers for ${PRECON_PYTHON_EXECUTABLE} "
    "(Debian: python3-dev; scripts/setup.sh test installs it), "
    "or configure with -DPRECON_BUILD_PYTHON=OFF")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR
    "PRECON_BUILD_PYTHON: pybind11 not found (Debian: pybind11-dev; "
    "scripts/setup.sh test installs it), or configure with -DPRECON_BUILD_PYTHON=OFF")
endif()

set(PRECON_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
# No link-time optimization (pybind11_add_module's default when this is not
# set): the bindings call into the libraries, which are not compiled for it,
# so it gained nothing, and it compiled the whole module again in one link
# step at the end of the build (23 s of a 7.5-minute build on 2 cores).
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
# One file per bound class or group (src/bindings.hpp); module.cpp only
# calls them.
pybind11_add_module(precon_python MODULE
  src/module.cpp
  src/checker.cpp
  src/convert.cpp
  src/dask.cpp
  src/dataframe.cpp
  src/event_log.cpp
  src/execution.cpp
  src/loading.cpp
  src/model.cpp
  src/options.cpp
  src/session.cpp
  src/steps.cpp
  src/task.cpp
  src/told.cpp)
target_link_libraries(precon_python PRIVATE precon_present precon_warnings)
target_include_directories(precon_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/src)
# Its sources in one unity batch (0: all of them), not two: a batch's cost
# is mostly pybind11's and the library headers' inline code, which every
# batch compiles again (56 -> 41 CPU-seconds, stop 48); the files keep
# their internal names apart.
# The bindings at -O1 in an optimized build: they convert arguments and
# call into the libraries, which keep the build type's level; -O1 compiles
# the module in 62% of -O3's time (43 -> 27 CPU-seconds, stop 51).
target_compile_options(precon_python PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
set_target_properties(precon_python PROPERTIES
  UNITY_BUILD_BATCH_SIZE 0
  OUTPUT_NAME _precon
  LIBRARY_OUTPUT_DIRECTORY ${PRECON_PYTHON_DIR}/precon)

# The pure-Python part, copied next to the extension (configure_file: an edit
# re-runs CMake at the next build).
set(PRECON_PYTHON_FILES
  precon/__init__.py
  precon/_errors.py
  precon/_frames.py
  precon/_mining.py
  precon/dask.py
  precon/_precon.pyi
  precon/py.typed)
foreach(file IN LISTS PRECON_PYTHON_FILES)
  configure_file(${file} ${PRECON_PYTHON_DIR}/${file} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the prefix: where the
# interpreter looks. Debian's python3 reads /usr/lib/python3/dist-packages for
# prefix /usr and lib/python3.X/dist-packages under /usr/local (and any other
# prefix, for PYTHONPATH); elsewhere the interpreter's own platlib scheme.
if(NOT DEFINED PRECON_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import sys, sysconfig, os
prefix = sys.argv[1]
ver = '%d.%d' % sys.version_info[:2]
if 'deb_system' in sysconfig.get_scheme_names():
    print('lib/python3/dist-packages' if prefix == '/usr' else 'lib/python' + ver + '/dist-packages')
else:
    path = sysconfig.get_path('platlib', 'posix_prefix', {'base': prefix, 'platbase': prefix})
    print(os.path.relpath(path, prefix))"
      ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE precon_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE precon_python_result)
  if(NOT precon_python_result EQUAL 0 OR precon_python_dir STREQUAL "")
    set(precon_python_dir lib/python3/dist-packages)
  endif()
  set(PRECON_PYTHON_INSTALL_DIR ${precon_python_dir} CACHE STRING
      "Where the Python package is installed, relative to the prefix")
endif()

if(PRECON_INSTALL)
  install(TARGETS precon_python LIBRARY DESTINATION ${PRECON_PYTHON_INSTALL_DIR}/precon
          COMPONENT python)
  foreach(file IN LISTS PRECON_PYTHON_FILES)
    install(FILES ${file} DESTINATION ${PRECON_PYTHON_INSTALL_DIR}/precon COMPONENT python)
  endforeach()
endif()
