cmake_minimum_required(VERSION 3.25)
project(sliver LANGUAGES CXX)

# sliver: sliding-mode verification toolkit. Layers: numerics -> verify/synthesis -> runtime -> app.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLIVER_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(SLIVER_BUILD_TESTS "Build the test suite" ON)
option(SLIVER_BUILD_BENCH "Build the benchmarks" ON)
option(SLIVER_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLIVER_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

# Interval code relies on the hardware rounding mode: the compiler must not assume round-to-nearest
# nor reassociate. -ffast-math is never used anywhere.
add_compile_options(-Wall -Wextra -Wpedantic -frounding-math -fno-fast-math)
# GCC 12 reports false -Wrestrict positives inside libstdc++ string code (GCC bug 105329).
add_compile_options(-Wno-restrict)
if(SLIVER_WERROR)
  add_compile_options(-Werror)
endif()
# A sanitizer report is an error: -fno-sanitize-recover stops the process so the test fails.
if(SLIVER_SANITIZE OR SLIVER_FUZZ)
  set(SLIVER_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
  add_compile_options(${SLIVER_SANITIZER_FLAGS})
  add_link_options(${SLIVER_SANITIZER_FLAGS})
endif()
if(SLIVER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SLIVER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for the libraries; each fuzz target links the libFuzzer driver itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
find_library(GMP_LIBRARY gmp REQUIRED)

include_directories(${PROJECT_SOURCE_DIR})
if(SLIVER_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(numerics)
foreach(layer verify synthesis plants runtime proofs_checks)
  add_subdirectory(${layer})
endforeach()
add_subdirectory(app)

if(SLIVER_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SLIVER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SLIVER_FUZZ)
  add_subdirectory(fuzz)
endif()
