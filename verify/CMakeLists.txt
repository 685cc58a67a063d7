file(GLOB SLIVER_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_verify STATIC ${SLIVER_VERIFY_SOURCES})
target_link_libraries(sliver_verify PUBLIC sliver_numerics TBB::tbb ZLIB::ZLIB)
# Distributed verify / pave (verify/distributed_*): MPI when installed (Open MPI from Debian);
# without it sliver builds as before and `mpirun` would only start independent copies.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(sliver_verify PRIVATE MPI::MPI_CXX)
  set_source_files_properties(distributed_cluster.cpp PROPERTIES COMPILE_DEFINITIONS SLIVER_HAVE_MPI)
else()
  message(WARNING "MPI not found: sliver verify / pave will not spread work over mpirun ranks")
endif()
