# One Catch2 executable per tests/test_*.cpp, registered with CTest test by test.
find_package(Catch2 2 REQUIRED)
include(Catch)
file(GLOB SLIVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SLIVER_TEST_SOURCES})
  # CMake splits a test name at ';' into two CTest entries whose filters match nothing, so such a
  # test would silently never run: refuse the name at configure time.
  file(STRINGS ${src} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(semicolon_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (CTest would never run it): ${semicolon_names}")
  endif()
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sliver_all Catch2::Catch2WithMain)
  # Tests read ../shared relative to the project root and call the built sliver binary.
  target_compile_definitions(${name} PRIVATE
    SLIVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLIVER_BINARY="$<TARGET_FILE:sliver>")
  add_dependencies(${name} sliver)
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
