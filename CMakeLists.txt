cmake_minimum_required(VERSION 3.25)
project(uamc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAMC_WITH_MPI "Build the MPI campaign engine (OpenMPI)" OFF)
option(UAMC_BUILD_TESTS "Build the Catch2 and pytest suites" ON)
option(UAMC_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(UAMC_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(UAMC_FUZZ "Build the libFuzzer target of the input readers (clang; the debug-asan preset)" OFF)

# Warnings are errors-clean by policy; -Werror only in CI presets so users are not blocked.
add_library(uamc_warnings INTERFACE)
target_compile_options(uamc_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(UAMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(UAMC_FUZZ)
  # Coverage instrumentation for libFuzzer (clang only); the debug-asan preset sets it with
  # UAMC_SANITIZE, so the suite and the fuzz target share one sanitized build.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UAMC_FUZZ needs clang (the debug-asan preset selects it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Reproducibility: no fused multiply-add contraction or fast-math, so that results are the
# same bits whatever the thread count (the arithmetic per trial never depends on scheduling).
add_compile_options(-ffp-contract=off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
# Double-precision Bullet only (adds -DBT_USE_DOUBLE_PRECISION); never mix with the float build.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

if(UAMC_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Version and git revision, recorded in every output file.
find_package(Git QUIET)
set(UAMC_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE UAMC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()

add_subdirectory(src)

# `cmake --install BUILD --prefix P`: P/bin/uamc, the analysis package at
# P/share/uamc/python/uamc_analysis (where the installed `uamc report` looks for it, next to
# its own bin/), the docs at P/share/doc/uamc.
install(TARGETS uamc RUNTIME DESTINATION bin)
install(DIRECTORY analysis/uamc_analysis DESTINATION share/uamc/python
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES README.md DESTINATION share/doc/uamc)
install(FILES analysis/README.md DESTINATION share/doc/uamc RENAME ANALYSIS.md)
install(DIRECTORY docs/ DESTINATION share/doc/uamc FILES_MATCHING PATTERN "*.md")

if(UAMC_FUZZ)
  add_subdirectory(fuzz)
endif()

if(UAMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAMC_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
