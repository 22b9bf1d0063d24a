# Dear ImGui from Debian (libimgui-dev): a static library with its GLFW and OpenGL 3 backends.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)

herd_scene_library(herd_studio studio_state.cpp studio_script.cpp studio_scene.cpp studio_ui.cpp studio.cpp)
target_link_libraries(herd_studio PUBLIC herd::anim herd::render herd::systems herd_scene_output herd_parade herd_vary
                                         nlohmann_json::nlohmann_json
                                  PRIVATE PkgConfig::IMGUI glfw)
