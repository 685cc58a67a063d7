# sliver_runtime: the closed-loop simulator, the control laws and observers of papers 000 and 004,
# scenario parsing, reproduction experiments and their outputs (CSV, gnuplot PNG, summary JSON).
# NLopt: the sampled linear program behind the super-twisting quartic form (super_twisting_certificate.cpp).
find_package(NLopt REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
file(GLOB SLIVER_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_runtime STATIC ${SLIVER_RUNTIME_SOURCES})
target_link_libraries(sliver_runtime PUBLIC sliver_numerics nlohmann_json::nlohmann_json TBB::tbb)
target_link_libraries(sliver_runtime PUBLIC sliver_plants sliver_synthesis sliver_verify)
target_link_libraries(sliver_runtime PRIVATE NLopt::nlopt_cxx)
