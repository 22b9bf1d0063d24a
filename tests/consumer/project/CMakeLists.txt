cmake_minimum_required(VERSION 3.25)
project(herd_consumer LANGUAGES CXX)

add_executable(consumer main.cpp)
if(HERD_SOURCE_DIR)
  # EXCLUDE_FROM_ALL: build only the herd targets this program links. Only herd::ecs here, so
  # the test stays quick; the installed package below links every module.
  add_subdirectory(${HERD_SOURCE_DIR} herd EXCLUDE_FROM_ALL)
  target_link_libraries(consumer PRIVATE herd::ecs)
else()
  find_package(herd 0.1 REQUIRED)
  target_link_libraries(consumer PRIVATE herd::ecs herd::anim herd::render herd::systems)
  target_compile_definitions(consumer PRIVATE HERD_CONSUMER_ALL_MODULES)
endif()
