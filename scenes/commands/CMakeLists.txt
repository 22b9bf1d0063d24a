# The command line: the commands live in a library so tests can drive them in-process.
# One source per line: each command appends its own.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)
herd_scene_library(herd_cli
  cli.cpp
  commands.cpp
  command_horse.cpp
  command_info.cpp
  command_vary.cpp
  command_parade.cpp
  command_soak.cpp
  command_studio.cpp
)
target_include_directories(herd_cli PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(herd_cli PUBLIC herd_scene_output herd_parade herd_vary herd_soak herd_studio herd_plot
                                      nlohmann_json::nlohmann_json)

add_executable(herd main.cpp)
target_link_libraries(herd PRIVATE herd_cli)
herd_warnings(herd)
install(TARGETS herd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
