# sliver_synthesis: Lyapunov / Riccati solvers with verified enclosures, DNN-observer Riccati
# feasibility, gains (pole placement, LQR/LQE, feedforward), and gain tuning (NLopt global search,
# Ipopt / NLopt local refinement) whose candidates go back through the verifier. Depends on numerics
# and verify (a sibling layer that does not depend on synthesis).
find_package(NLopt REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
# pagmo2 (Debian libpagmo-dev): differential evolution (differential_evolution.cpp).
find_package(Pagmo REQUIRED CONFIG)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# DSDP (Debian libdsdp-dev ships no pkg-config or CMake file): the SDP solver behind lmi_dsdp.cpp.
find_path(DSDP_INCLUDE_DIR dsdp5.h PATH_SUFFIXES dsdp REQUIRED)
find_library(DSDP_LIBRARY dsdp REQUIRED)
file(GLOB SLIVER_SYNTHESIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_synthesis STATIC ${SLIVER_SYNTHESIS_SOURCES})
target_link_libraries(sliver_synthesis PUBLIC sliver_numerics sliver_verify PRIVATE NLopt::nlopt_cxx Pagmo::pagmo PkgConfig::IPOPT
                      ${DSDP_LIBRARY})
target_include_directories(sliver_synthesis PRIVATE ${DSDP_INCLUDE_DIR})
