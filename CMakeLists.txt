cmake_minimum_required(VERSION 3.18)
project(fedem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Portable by default: a build runs on any x86-64 machine. The benchmarks (tools/bench*.sh, the
# numbers in docs/benchmarks.md) use -DFEDEM_NATIVE=ON; the results are the same bits either way
# (no FMA contraction, below), which the suite's stored references check.
option(FEDEM_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
# Warnings in fedem's own code (src/, tests/) as errors; tools/test.sh turns it on. The system
# headers (PETSc, HDF5, MPI, Eigen, METIS) are SYSTEM includes: their warnings are not ours.
option(FEDEM_WERROR "Treat compiler warnings in fedem's own code as errors" OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(FEDEM_NATIVE)
  add_compile_options($<$<CONFIG:Release>:-march=native>)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(FEDEM_WERROR)
  add_compile_options(-Werror)
  if(FEDEM_NATIVE)
    # GCC 12 warns of uninitialised lanes in Eigen's AVX-512 reductions inlined into the FE tests,
    # from GCC's own intrinsics header: false positives that -isystem cannot silence once inlined.
    add_compile_options(-Wno-error=maybe-uninitialized -Wno-error=uninitialized)
  endif()
endif()
# No FMA contraction: the compiler would fuse a * b + c differently in each place a kernel is
# inlined (the vectorised force loop, the scalar wall and facet loops, the tests' direct calls) and
# only on CPUs with FMA (-march=native), so the same contact could round differently and the
# stored bitwise references would depend on the build machine. No errno from sqrt, so that loops
# using it vectorise (results are unchanged).
add_compile_options(-ffp-contract=off -fno-math-errno)

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC QUIET IMPORTED_TARGET PETSc)
if(NOT PETSC_FOUND)
  message(FATAL_ERROR "fedem: PETSc not found through pkg-config (module 'PETSc'). "
                      "Install Debian's petsc-dev (tools/setup.sh does) or set PKG_CONFIG_PATH.")
endif()
if(PETSC_VERSION VERSION_LESS 3.18)
  message(FATAL_ERROR "fedem: PETSc ${PETSC_VERSION} found, fedem needs PETSc >= 3.18.")
endif()
message(STATUS "fedem: PETSc ${PETSC_VERSION}")

find_package(MPI REQUIRED COMPONENTS C CXX)
pkg_check_modules(HDF5MPI REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)

add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
