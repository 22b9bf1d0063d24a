# cmake -P script: configures, builds and runs tests/consumer/project against herd.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): '${ARGN}' failed with ${status}")
  endif()
endfunction()

set(consumer_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
# A sanitized herd needs the sanitizer runtimes in the program that links it.
if(SANITIZE)
  list(APPEND consumer_args "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined"
       "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
if(MODE STREQUAL "install")
  step(${CMAKE_COMMAND} --install ${HERD_BINARY_DIR} --prefix ${WORK_DIR}/prefix)
  list(APPEND consumer_args -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
else()
  list(APPEND consumer_args -DHERD_SOURCE_DIR=${HERD_SOURCE_DIR})
endif()

step(${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/build ${consumer_args})
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
step(${WORK_DIR}/build/consumer)
