file(GLOB SLIVER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SLIVER_APP_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
# Everything the command line is made of, also linked into the tests.
add_library(sliver_all STATIC ${SLIVER_APP_SOURCES})
target_link_libraries(sliver_all PUBLIC sliver_numerics sliver_verify sliver_synthesis sliver_plants
                      sliver_runtime sliver_check nlohmann_json::nlohmann_json CLI11::CLI11 TBB::tbb)
add_executable(sliver main.cpp)
target_link_libraries(sliver PRIVATE sliver_all)
