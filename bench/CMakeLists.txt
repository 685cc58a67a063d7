# bench_numerics: ns per operation of plain doubles, sliver intervals (new rigorous kernels), the old
# MPFR-backed sliver kernels, and MPFI at 53 bits, on the same cycled arrays of random inputs.
# Run: build/bench/bench_numerics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
find_library(MPFI_LIBRARY mpfi REQUIRED)
find_path(MPFI_INCLUDE_DIR mpfi.h REQUIRED)
add_executable(bench_numerics bench_numerics.cpp)
target_include_directories(bench_numerics PRIVATE ${MPFI_INCLUDE_DIR})
target_link_libraries(bench_numerics PRIVATE sliver_numerics benchmark::benchmark ${MPFI_LIBRARY}
                      PkgConfig::MPFR ${GMP_LIBRARY})

# bench_verify: the verifier's reference problems in-process (docs/benchmarks.md).
add_executable(bench_verify bench_verify.cpp)
target_link_libraries(bench_verify PRIVATE sliver_all benchmark::benchmark)
target_compile_definitions(bench_verify PRIVATE SLIVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # bench/scaling/*.json

# bench_tuning: the built-in `sliver tune` specs in-process (docs/synthesis.md, "Tuning").
add_executable(bench_tuning bench_tuning.cpp)
target_link_libraries(bench_tuning PRIVATE sliver_all benchmark::benchmark)

# bench_runtime: closed-loop steps per second (docs/runtime.md).
add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE sliver_all)

# bench_cart_pendulum: paper 003's boundary-layer law and its ultimate-bound certificate (docs/runtime.md).
add_executable(bench_cart_pendulum bench_cart_pendulum.cpp)
target_link_libraries(bench_cart_pendulum PRIVATE sliver_all)
# bench_pendulum: the paper-002 simulation, identification (LS, DE) and reaching certificate (docs/runtime.md).
add_executable(bench_pendulum bench_pendulum.cpp)
target_link_libraries(bench_pendulum PRIVATE sliver_all benchmark::benchmark)

# bench_synthesis: Lyapunov float solve and enclosure against SLICOT's SB03MD (libslicot-dev, Fortran;
# linked only here). Built when SLICOT is installed.
find_library(SLICOT_LIBRARY slicot)
if(SLICOT_LIBRARY)
  add_executable(bench_synthesis bench_synthesis.cpp)
  target_link_libraries(bench_synthesis PRIVATE sliver_synthesis benchmark::benchmark ${SLICOT_LIBRARY})
endif()

# bench_hosm: super-twisting with a 5th-order differentiator, steps per second (docs/runtime.md).
add_executable(bench_hosm bench_hosm.cpp)
target_link_libraries(bench_hosm PRIVATE sliver_all)
# bench_dnn: DNN observer steps per second and the paper-001 closed loops (docs/runtime.md).
add_executable(bench_dnn bench_dnn.cpp)
target_link_libraries(bench_dnn PRIVATE sliver_all)

# bench_distributed: replay of a pave's per-box costs through the MPI scheduler, 1..64 ranks
# (docs/verify.md, "Distributed runs"); bench_distributed.sh measures 1 and 2 real ranks.
add_executable(bench_distributed bench_distributed.cpp)
target_link_libraries(bench_distributed PRIVATE sliver_all)
