cmake_minimum_required(VERSION 3.25)
project(quadlab VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(QUADLAB_BUILD_SERVER "Build the quadlab server and CLI" ON)
option(QUADLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(QUADLAB_BUILD_BENCH "Build the Google Benchmark suites" ON)
# The instruction set. "auto" (the default) builds for x86-64-v3 (AVX2, FMA: 5–11 % faster
# solves, README "Performance") when the building machine runs it, else for any x86-64
# ("baseline"). A v3 binary does not start on an older CPU: build for baseline to copy it to
# other machines, such as the nodes of a mixed Slurm cluster. "native" tunes for this CPU.
set(QUADLAB_ARCH auto CACHE STRING "Instruction set: auto, baseline, x86-64-v3 or native")
set_property(CACHE QUADLAB_ARCH PROPERTY STRINGS auto baseline x86-64-v3 native)

# Unity builds: each target compiles its sources in batches of 8 in one translation unit. The
# header-first library (~25 s of -O2 a file that flies a plan) is then compiled once a batch, not
# once a file: a fresh Release build with tests and benchmarks took 8 min on 2 cores, against
# ~21 min file by file. Names at file scope must be unique within a target (shared test helpers
# live in headers).
option(QUADLAB_UNITY "Unity (jumbo) builds of every target" ON)
set(CMAKE_UNITY_BUILD ${QUADLAB_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

# scripts/test.sh --sanitize address,undefined | thread: instrumented builds of the C++ suites.
set(QUADLAB_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), e.g. address,undefined or thread")

add_compile_options(-Wall -Wextra -Wpedantic)
if(QUADLAB_SANITIZE)
  # -g1: line tables, enough for the reports' file:line. (A plain -g here came after the build
  # type's -gline-tables-only and won: full debug info made the ASan build ~1.5x slower.)
  add_compile_options(-fsanitize=${QUADLAB_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
  add_link_options(-fsanitize=${QUADLAB_SANITIZE})
endif()

set(QUADLAB_MARCH "")
if(QUADLAB_ARCH STREQUAL "auto")
  # glibc's loader lists the x86-64 levels this CPU supports (as of glibc 2.33).
  execute_process(COMMAND /lib64/ld-linux-x86-64.so.2 --help OUTPUT_VARIABLE levels ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND levels MATCHES "x86-64-v3 \\(supported" AND NOT CMAKE_CROSSCOMPILING)
    set(QUADLAB_MARCH x86-64-v3)
  endif()
elseif(QUADLAB_ARCH MATCHES "^(x86-64-v3|native)$")
  set(QUADLAB_MARCH ${QUADLAB_ARCH})
elseif(NOT QUADLAB_ARCH STREQUAL "baseline")
  message(FATAL_ERROR "QUADLAB_ARCH is '${QUADLAB_ARCH}': use auto, baseline, x86-64-v3 or native")
endif()
if(QUADLAB_MARCH)
  add_compile_options(-march=${QUADLAB_MARCH})
  message(STATUS "quadlab: QUADLAB_ARCH=${QUADLAB_ARCH}: -march=${QUADLAB_MARCH}")
else()
  message(STATUS "quadlab: QUADLAB_ARCH=${QUADLAB_ARCH}: the compiler's baseline (any x86-64)")
endif()
# The AVX2 Riccati stage (riccati.hpp; x86-64-v3 only): 25 % off the backward sweep, but it
# agrees with the exact scalar step to rounding, not bit for bit (README "Performance").
option(QUADLAB_FAST_MATH_KERNELS "Run the vectorised kernels that round differently from the exact path" OFF)
if(QUADLAB_FAST_MATH_KERNELS)
  add_compile_definitions(QUADLAB_FAST_MATH_KERNELS)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The control library: header-only, Eigen and std only.
add_library(quadlab_core INTERFACE)
target_include_directories(quadlab_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadlab_core INTERFACE Eigen3::Eigen)
add_library(quadlab::core ALIAS quadlab_core)

if(QUADLAB_BUILD_SERVER)
  add_subdirectory(server)
endif()

if(QUADLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QUADLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
