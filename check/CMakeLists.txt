# The independent certificate checker: depends on the expression parser (sliver_numerics) and MPFI,
# not on the verifier.
find_library(MPFI_LIBRARY mpfi REQUIRED)
find_path(MPFI_INCLUDE_DIR mpfi.h REQUIRED)
file(GLOB SLIVER_CHECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_check STATIC ${SLIVER_CHECK_SOURCES})
target_include_directories(sliver_check PUBLIC ${MPFI_INCLUDE_DIR})
target_link_libraries(sliver_check PUBLIC sliver_numerics ${MPFI_LIBRARY} PkgConfig::MPFR ZLIB::ZLIB)
