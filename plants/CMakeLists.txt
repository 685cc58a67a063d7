# sliver_plants: plant models as plain data plus expressions (paper 000 motor rig and Itô example,
# paper 004 tutorial and electropneumatic actuator). Depends on numerics only, so the simulator
# (runtime/) and the verifier (verify/) can both use it.
file(GLOB SLIVER_PLANTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sliver_plants STATIC ${SLIVER_PLANTS_SOURCES})
target_link_libraries(sliver_plants PUBLIC sliver_numerics)
