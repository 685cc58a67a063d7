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
# The Python module (python/) needs pybind11 and NumPy; it is built when both are found unless
# SLIVER_PYTHON is set OFF. Debian's interpreter is the default, so its packages are the ones used.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the sliver module")
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND NOT SLIVER_FUZZ)
  set(SLIVER_PYTHON_DEFAULT ON)
else()
  set(SLIVER_PYTHON_DEFAULT OFF)
endif()
option(SLIVER_PYTHON "Build the sliver Python module (pybind11, NumPy)" ${SLIVER_PYTHON_DEFAULT})

# Interval code relies on the hardware rounding mode: the compiler must not assume round-to-nearest
# nor reassociate. -ffast-math is never used anywhere.
add_compile_options(-Wall -Wextra -Wpedantic -frounding-math -fno-fast-math)
# GCC 12 reports false -Wrestrict positives inside libstdc++ string code (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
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
# The Python module is a shared object that links the static libraries: they must be PIC.
if(SLIVER_PYTHON)
  set_target_properties(sliver_numerics sliver_verify sliver_synthesis sliver_plants sliver_runtime sliver_all
                        PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()
include(cmake/SliverInstall.cmake)

if(SLIVER_BUILD_TESTS)
  add_subdirectory(tests)
  # The consumer links the installed static libraries: not with sanitizer-instrumented ones.
  if(NOT SLIVER_SANITIZE)
    add_subdirectory(examples)
  endif()
endif()
if(SLIVER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SLIVER_FUZZ)
  add_subdirectory(fuzz)
endif()
