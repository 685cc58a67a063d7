# libFuzzer targets, one per fuzz_*.cpp, built only with -DSLIVER_FUZZ=ON and clang (the libraries are
# then compiled with coverage instrumentation, ASan and UBSan by the top-level CMakeLists). Each
# target has a committed seed corpus in corpus/NAME/; scripts/run_tests.sh runs them briefly and
# docs/testing.md says how to run them longer.
file(GLOB SLIVER_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(sliver_fuzzers)
# Each target links only the layer it reads with, so the first ones can run before all is built.
set(fuzz_expression_LIBS sliver_numerics)
set(fuzz_synth_spec_LIBS sliver_numerics)
set(fuzz_verify_spec_LIBS sliver_verify)
set(fuzz_scenario_LIBS sliver_runtime)
foreach(src ${SLIVER_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(DEFINED ${name}_LIBS)
    target_link_libraries(${name} PRIVATE ${${name}_LIBS})
  else()
    target_link_libraries(${name} PRIVATE sliver_all)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(sliver_fuzzers ${name})
endforeach()
