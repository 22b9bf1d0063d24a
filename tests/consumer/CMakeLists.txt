# A tiny program built against herd twice: once through find_package(herd) on an installed copy,
# once through add_subdirectory on the source tree.
foreach(mode install subdirectory)
  add_test(NAME consumer.${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DHERD_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DHERD_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
      -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
      -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DSANITIZE=${HERD_SANITIZE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(consumer.${mode} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
