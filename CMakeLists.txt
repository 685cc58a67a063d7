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

# Interval code relies on the hardware rounding mode: the compiler must not assume round-to-nearest
# nor reassociate. -ffast-math is never used anywhere.
add_compile_options(-Wall -Wextra -Wpedantic -frounding-math -fno-fast-math)
# GCC 12 reports false -Wrestrict positives inside libstdc++ string code (GCC bug 105329).
add_compile_options(-Wno-restrict)
if(SLIVER_WERROR)
  add_compile_options(-Werror)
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
