# One GoogleTest executable per module, mirroring the source tree; every test has a CTest timeout.
find_package(GTest REQUIRED)
include(GoogleTest)

# herd_test_executable(NAME SOURCES... LIBS libs... [TIMEOUT seconds])
function(herd_test_executable name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  herd_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

# The Khronos sample Fox, a model herd did not make; shared by every developer and CI beside the
# checkout, never copied into it. Tests that read it are registered only where it is.
set(HERD_FOX_MODEL "${PROJECT_SOURCE_DIR}/../shared/models/Fox.glb")
if(EXISTS "${HERD_FOX_MODEL}")
  cmake_path(NORMAL_PATH HERD_FOX_MODEL)
else()
  message(STATUS "herd: ${HERD_FOX_MODEL} not found: the tests on the Fox are not registered")
  unset(HERD_FOX_MODEL)
endif()

foreach(module ecs anim render systems scenes consumer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
