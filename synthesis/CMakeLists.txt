# sliver_synthesis: Lyapunov / Riccati solvers with verified enclosures, DNN-observer Riccati
# feasibility, gains (pole placement, LQR/LQE, feedforward). Depends only on numerics.
file(GLOB SLIVER_SYNTHESIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_synthesis STATIC ${SLIVER_SYNTHESIS_SOURCES})
target_link_libraries(sliver_synthesis PUBLIC sliver_numerics)
