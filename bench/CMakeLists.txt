# Google Benchmark programs, opt-in (never part of the test run). Each writes JSON with
#   --benchmark_out=FILE --benchmark_out_format=json
find_package(benchmark REQUIRED)

# herd_benchmark(NAME SOURCES... LIBS libs...)
function(herd_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})  # noise_yardstick.hpp
  herd_warnings(${name})
endfunction()

foreach(module ecs anim render systems scenes)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
