herd_scene_library(herd_scene_output output_file.cpp output_folder.cpp progress.cpp stop_on_signal.cpp)
target_link_libraries(herd_scene_output PUBLIC herd::anim nlohmann_json::nlohmann_json)
