# The `herd` executable: command-line front end over the modules.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)
find_package(nlohmann_json REQUIRED)

# The commands live in a library so tests can drive them in-process.
add_library(herd_cli STATIC cli.cpp commands.cpp command_horse.cpp command_info.cpp)
target_include_directories(herd_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_features(herd_cli PUBLIC cxx_std_20)
target_link_libraries(herd_cli PUBLIC herd::anim PRIVATE nlohmann_json::nlohmann_json)
herd_warnings(herd_cli)

add_executable(herd main.cpp)
target_link_libraries(herd PRIVATE herd_cli)
herd_warnings(herd)
install(TARGETS herd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
