# `cmake --install build --prefix P`: the libraries (exported as sliver::numerics, sliver::verify,
# sliver::synthesis, sliver::plants, sliver::runtime), their headers under P/include/sliver/<layer>/,
# the sliver executable and a package config (P/lib/cmake/sliver) that finds the dependencies.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SLIVER_EXPORTED_LAYERS numerics verify synthesis plants runtime)
foreach(layer ${SLIVER_EXPORTED_LAYERS})
  # Inside the library the headers include each other as "layer/file.hpp": the consumer gets
  # include/sliver on its path for that, and include/ for <sliver/layer/file.hpp>.
  target_include_directories(sliver_${layer} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sliver>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(sliver_${layer} PROPERTIES EXPORT_NAME ${layer})
  install(TARGETS sliver_${layer} EXPORT sliverTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sliver/${layer}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(TARGETS sliver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT sliverTargets NAMESPACE sliver:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sliver)
# The config finds MPI only when this build linked it (verify/CMakeLists.txt finds it optionally).
get_target_property(SLIVER_VERIFY_LINKS sliver_verify LINK_LIBRARIES)
if("MPI::MPI_CXX" IN_LIST SLIVER_VERIFY_LINKS)
  set(SLIVER_CONFIG_FIND_MPI "find_dependency(MPI COMPONENTS CXX)")
else()
  set(SLIVER_CONFIG_FIND_MPI "")
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sliverConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/sliverConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sliver)
install(FILES ${PROJECT_BINARY_DIR}/sliverConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sliver)
