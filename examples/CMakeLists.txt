# Tests of the examples: the consumer project built against an installed copy of this build, and
# the notebooks executed headless (with the Python module).
set(SLIVER_EXAMPLE_PREFIX ${CMAKE_BINARY_DIR}/example-install)
add_test(NAME examples.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${SLIVER_EXAMPLE_PREFIX}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCXX=${CMAKE_CXX_COMPILER}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(examples.consumer PROPERTIES RESOURCE_LOCK example-install)
if(SLIVER_PYTHON)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import nbconvert, ipykernel, matplotlib" RESULT_VARIABLE SLIVER_NO_NBCONVERT
                  OUTPUT_QUIET ERROR_QUIET)
  if(SLIVER_NO_NBCONVERT)
    message(WARNING "nbconvert, ipykernel or matplotlib missing for ${Python3_EXECUTABLE}: the notebooks are not run")
  else()
    set(SLIVER_NOTEBOOK_OUT ${CMAKE_BINARY_DIR}/notebooks)
    file(MAKE_DIRECTORY ${SLIVER_NOTEBOOK_OUT})
    file(GLOB SLIVER_NOTEBOOKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/*.ipynb)
    foreach(nb ${SLIVER_NOTEBOOKS})
      get_filename_component(name ${nb} NAME_WE)
      # The kernel is the interpreter that runs nbconvert (ipykernel's own spec), with the module on its path.
      add_test(NAME examples.notebook.${name}
               COMMAND ${Python3_EXECUTABLE} -m nbconvert --to notebook --execute --output-dir ${SLIVER_NOTEBOOK_OUT}
                       --ExecutePreprocessor.timeout=120 ${nb})
      set_tests_properties(examples.notebook.${name} PROPERTIES ENVIRONMENT
                           "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;SLIVER_NOTEBOOK_OUT=${SLIVER_NOTEBOOK_OUT}")
    endforeach()
  endif()
endif()
