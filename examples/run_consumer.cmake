# cmake -DBUILD_DIR= -DPREFIX= -DSOURCE= -DCXX= [-DLAUNCHER=] -P run_consumer.cmake: installs the
# build into a fresh PREFIX, configures and builds the consumer project against it, and runs it.
file(REMOVE_RECURSE ${PREFIX})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE} -B ${PREFIX}/consumer-build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${PREFIX} ${launcher})
run(${CMAKE_COMMAND} --build ${PREFIX}/consumer-build)
run(${PREFIX}/consumer-build/consumer)
