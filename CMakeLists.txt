cmake_minimum_required(VERSION 3.25)
project(rotorgen VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROTOR_BUILD_GENERATOR "Build the GiNaC-based equation generator" ON)
option(ROTOR_BUILD_TESTS "Build the test suite" ON)
option(ROTOR_BUILD_BENCH "Build the benchmarks" OFF)
option(ROTOR_FUZZ "Build only the parser libFuzzer targets in fuzz/ (clang; scripts/fuzz)" OFF)
# The Python module `rotor` (python/, pybind11 + numpy from Debian; docs/python.md): ON in scripts/setup, OFF in
# scripts/test_sanitized (an ASan-instrumented extension needs the sanitizer runtime preloaded into python). The
# interpreter is Debian's /usr/bin/python3 unless ROTOR_PYTHON names another (a pyenv python3 on PATH is not the one
# Debian's pybind11 and numpy are installed for).
option(ROTOR_BUILD_PYTHON "Build the Python module (pybind11, numpy)" OFF)
set(ROTOR_PYTHON "/usr/bin/python3" CACHE FILEPATH "The Python interpreter the module is built for and tested with")
# `rotor sweep` across processes on MPI (docs/mpi.md; Debian's libopenmpi-dev): ON in scripts/setup when MPI is found,
# OFF in scripts/test_sanitized (Open MPI's own allocations show as leaks under LeakSanitizer).
option(ROTOR_MPI "Build rotor sweep with MPI (mpirun -n N rotor sweep ...)" OFF)
if(ROTOR_MPI)
  enable_language(C)  # FindMPI's C component (the C interface is all cli/mpi.cpp uses)
endif()


set(ROTOR_WARNINGS -Wall -Wextra -Wpedantic)

# Unity build of the hand-written targets (docs/performance.md, "CI budget"): scripts/setup and
# scripts/test_sanitized turn it on; OFF by default so that an edit recompiles one file, not its batch.
# ROTOR_UNITY_BATCH overrides every target's batch size (0: one batch per target), for measuring.
option(ROTOR_UNITY_BUILD "Compile the libraries, CLIs and test programs in unity batches" OFF)
set(ROTOR_UNITY_BATCH "" CACHE STRING "Batch size of every unity target (empty: the per-target sizes)")
function(rotor_unity target batch)
  if(ROTOR_UNITY_BUILD)
    if(NOT ROTOR_UNITY_BATCH STREQUAL "")
      set(batch ${ROTOR_UNITY_BATCH})
    endif()
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
endfunction()

# Sanitizers for every target (tests included): -DROTOR_SANITIZE=address,undefined (a comma list for -fsanitize=).
set(ROTOR_SANITIZE "" CACHE STRING "Comma list of sanitizers for -fsanitize= (e.g. address,undefined); empty: none")
if(ROTOR_SANITIZE)
  set(_rotor_san_flags -fsanitize=${ROTOR_SANITIZE} -fno-omit-frame-pointer)
  if(ROTOR_SANITIZE MATCHES "undefined")
    list(APPEND _rotor_san_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${_rotor_san_flags})
  add_link_options(${_rotor_san_flags})
  message(STATUS "rotorgen: sanitizers ${ROTOR_SANITIZE}")
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)

if(ROTOR_FUZZ)
  # The parsers and their fuzz targets only (fuzz/CMakeLists.txt); nothing else is configured.
  pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
  add_subdirectory(fuzz)
  return()
endif()

if(ROTOR_BUILD_GENERATOR)
  pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
  add_subdirectory(generator)
endif()

add_subdirectory(runtime)

if(ROTOR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# after tests/ (enable_testing): python/ adds its tests
if(ROTOR_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ROTOR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
