# Executable checks of the papers' claims: each program exits 0 when the claim is reproduced by a
# certified computation, and is registered as a test.
file(GLOB SLIVER_PROOF_CHECKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/check_*.cpp)
foreach(src ${SLIVER_PROOF_CHECKS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sliver_verify sliver_runtime)
  add_test(NAME proofs_checks.${name} COMMAND ${name})
endforeach()
