# The sliver Python module: python/sliver/ (pure Python) around _sliver (pybind11), laid out in
# <build>/python/sliver so that PYTHONPATH=<build>/python imports it, and installed the same way.
file(GLOB SLIVER_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_sliver NO_EXTRAS ${SLIVER_PYTHON_SOURCES})
target_link_libraries(_sliver PRIVATE sliver_all Python3::NumPy)
set(SLIVER_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/sliver)
set_target_properties(_sliver PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SLIVER_PYTHON_DIR})
file(GLOB SLIVER_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sliver/*.py)
foreach(f ${SLIVER_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SLIVER_PYTHON_DIR}/${name} COPYONLY)
endforeach()
set(SLIVER_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH "Where the sliver module is installed, under the prefix")
install(TARGETS _sliver LIBRARY DESTINATION ${SLIVER_PYTHON_INSTALL_DIR}/sliver)
install(FILES ${SLIVER_PYTHON_FILES} DESTINATION ${SLIVER_PYTHON_INSTALL_DIR}/sliver)

if(SLIVER_BUILD_TESTS)
  # One CTest test per pytest file, so that ctest -j runs them side by side.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, mpmath" RESULT_VARIABLE SLIVER_NO_PYTEST
                  OUTPUT_QUIET ERROR_QUIET)
  if(SLIVER_NO_PYTEST)
    message(WARNING "pytest or mpmath not importable by ${Python3_EXECUTABLE}: the Python tests are not registered")
  else()
    file(GLOB SLIVER_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(t ${SLIVER_PYTESTS})
      get_filename_component(name ${t} NAME_WE)
      add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
      set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
                           "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
    endforeach()
  endif()
endif()

# The C++ baseline of python/bench/bench_overhead.py (docs/python.md, "Overhead").
if(SLIVER_BUILD_BENCH)
  add_executable(bench_verify_cpp bench/verify_cpp.cpp)
  target_link_libraries(bench_verify_cpp PRIVATE sliver_all)
  set_target_properties(bench_verify_cpp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
