# Shared settings for herd's targets.

# Warnings every herd target compiles clean with.
function(herd_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# Sanitizers, applied to everything when HERD_SANITIZE is on. GCC's `undefined` leaves out a
# float converted to an integer it does not fit (clang's, in the fuzz build, has it): a hostile
# model's coordinates of 1e30 reach such conversions, so it is asked for by name.
if(HERD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# herd_module(NAME [INTERFACE]) declares the library herd_NAME, exported as herd::NAME,
# with its public headers in NAME/include. Sources are added by the caller.
function(herd_module name)
  cmake_parse_arguments(ARG "INTERFACE" "" "" ${ARGN})
  set(target herd_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} STATIC)
    set(scope PUBLIC)
    herd_warnings(${target})
  endif()
  add_library(herd::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(${target} ${scope} cxx_std_20)
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${target} EXPORT herdTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# herd_config_dependency(ARGS...) records a find_dependency(ARGS...) line for herdConfig.cmake,
# so consumers of the installed package find what the exported modules link against.
function(herd_config_dependency)
  string(JOIN " " args ${ARGN})
  set_property(GLOBAL APPEND PROPERTY HERD_CONFIG_DEPENDENCIES "find_dependency(${args})")
endfunction()

# herd_pkg_config(NAME) finds pkg-config module NAME as the imported target PkgConfig::NAME
# (once, globally, so several modules may ask) and records the same look-up for herdConfig.cmake.
# OpenImageIO goes through here: Debian's OpenImageIOConfig.cmake names /usr/include/opencv4,
# which exists only when OpenCV's headers happen to be installed, and then fails the generate step.
function(herd_pkg_config name)
  if(NOT TARGET PkgConfig::${name})
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(${name} REQUIRED IMPORTED_TARGET GLOBAL ${name})
  endif()
  herd_config_dependency(PkgConfig)
  set_property(GLOBAL APPEND PROPERTY HERD_CONFIG_DEPENDENCIES
    "pkg_check_modules(${name} REQUIRED IMPORTED_TARGET ${name})")
endfunction()
