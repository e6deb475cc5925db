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
# Off by default: it measured no faster here and makes Eigen-heavy files compile ~1.8× slower.
option(QUADLAB_NATIVE "Tune for this CPU (-march=native)" OFF)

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
if(QUADLAB_NATIVE)
  add_compile_options(-march=native)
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
