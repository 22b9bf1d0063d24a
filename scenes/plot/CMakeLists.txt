herd_scene_library(herd_plot font.cpp plot.cpp)
target_link_libraries(herd_plot PUBLIC herd::anim PRIVATE herd::render)
