herd_scene_library(herd_scene_output output_file.cpp progress.cpp)
target_link_libraries(herd_scene_output PUBLIC herd::anim)
