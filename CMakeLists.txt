cmake_minimum_required(VERSION 3.25)
project(herd VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Entity-component crowd simulation with procedural variations")

# A top-level build gets tests and benchmarks; a consumer's add_subdirectory does not.
if(PROJECT_IS_TOP_LEVEL)
  set(herd_default_extras ON)
else()
  set(herd_default_extras OFF)
endif()
option(HERD_BUILD_TESTS "Build herd's tests" ${herd_default_extras})
option(HERD_BUILD_BENCH "Build herd's benchmarks" ${herd_default_extras})
option(HERD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HERD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; ASan, UBSan, assertions on)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Release means -O2 here (CMake's own default is -O3); a value the user set is kept.
foreach(lang C CXX)
  if(CMAKE_${lang}_FLAGS_RELEASE STREQUAL "-O3 -DNDEBUG")
    set(CMAKE_${lang}_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags" FORCE)
  endif()
endforeach()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

include(GNUInstallDirs)
include(cmake/herd_module.cmake)

if(HERD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HERD_FUZZ needs clang and libFuzzer (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  # Every library is instrumented for coverage and checked; -UNDEBUG keeps assertions on whatever
  # the build type, so a fuzz run is a debug-style run at the optimiser's speed.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(ecs)
add_subdirectory(anim)
add_subdirectory(render)
add_subdirectory(systems)
add_subdirectory(scenes)

if(HERD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HERD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HERD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install and export: find_package(herd) gives herd::ecs and the other module targets.
include(CMakePackageConfigHelpers)
set(HERD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/herd)
install(EXPORT herdTargets NAMESPACE herd:: DESTINATION ${HERD_CMAKE_DIR})
get_property(herd_deps GLOBAL PROPERTY HERD_CONFIG_DEPENDENCIES)
list(REMOVE_DUPLICATES herd_deps)
string(JOIN "\n" HERD_CONFIG_DEPENDENCIES ${herd_deps})
configure_package_config_file(cmake/herdConfig.cmake.in
  ${PROJECT_BINARY_DIR}/herdConfig.cmake INSTALL_DESTINATION ${HERD_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/herdConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/herdConfig.cmake ${PROJECT_BINARY_DIR}/herdConfigVersion.cmake
  DESTINATION ${HERD_CMAKE_DIR})
