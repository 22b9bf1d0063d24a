cmake_minimum_required(VERSION 3.25)
project(herd_consumer LANGUAGES CXX)

if(HERD_SOURCE_DIR)
  # EXCLUDE_FROM_ALL: build only the herd targets this program links.
  add_subdirectory(${HERD_SOURCE_DIR} herd EXCLUDE_FROM_ALL)
else()
  find_package(herd 0.1 REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE herd::ecs)
