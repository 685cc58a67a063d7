file(GLOB SLIVER_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_verify STATIC ${SLIVER_VERIFY_SOURCES})
target_link_libraries(sliver_verify PUBLIC sliver_numerics TBB::tbb ZLIB::ZLIB)
