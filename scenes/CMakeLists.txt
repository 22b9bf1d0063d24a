# The `herd` executable: command-line front end over the modules.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)
find_package(nlohmann_json REQUIRED)

# The commands live in a library so tests can drive them in-process.
# One source per line: each command appends its own.
add_library(herd_cli STATIC
  cli.cpp
  commands.cpp
  command_horse.cpp
  command_info.cpp
  output_file.cpp
  stop_on_signal.cpp
  command_vary.cpp
  vary.cpp
  progress.cpp
  soak.cpp
  plot.cpp
  parade.cpp
  command_parade.cpp
  soak_runner.cpp
  command_soak.cpp
)
target_include_directories(herd_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_features(herd_cli PUBLIC cxx_std_20)
# Public: soak.hpp names nlohmann::json (json_fwd.hpp) in its interface.
target_link_libraries(herd_cli PUBLIC herd::anim herd::render herd::systems nlohmann_json::nlohmann_json)
herd_warnings(herd_cli)

add_executable(herd main.cpp)
target_link_libraries(herd PRIVATE herd_cli)
herd_warnings(herd)
install(TARGETS herd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
