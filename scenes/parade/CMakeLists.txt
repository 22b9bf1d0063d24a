herd_scene_library(herd_parade
  parade_options.cpp
  parade_model.cpp
  stage.cpp
  orbit.cpp
  coat_memory.cpp
  frame_stats.cpp
  frame_image.cpp
  parade.cpp
  parade_report.cpp
)
target_link_libraries(herd_parade PUBLIC herd::anim herd::render herd::systems herd_scene_output PRIVATE nlohmann_json::nlohmann_json)
