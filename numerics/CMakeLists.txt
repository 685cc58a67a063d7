file(GLOB SLIVER_NUMERICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_numerics STATIC ${SLIVER_NUMERICS_SOURCES})
target_link_libraries(sliver_numerics PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json PkgConfig::MPFR ${GMP_LIBRARY})
