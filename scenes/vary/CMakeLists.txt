herd_scene_library(herd_vary vary.cpp vary_report.cpp vary_runner.cpp)
# Public: vary_report.hpp names nlohmann::ordered_json in its interface.
target_link_libraries(herd_vary PUBLIC herd::anim herd::render herd::systems herd_scene_output
                                       nlohmann_json::nlohmann_json)
