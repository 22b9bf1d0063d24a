herd_scene_library(herd_soak soak.cpp soak_report.cpp process_memory.cpp soak_runner.cpp soak_plot.cpp)
# Public: soak_report.hpp names nlohmann::json in its interface.
target_link_libraries(herd_soak PUBLIC herd_parade herd_plot nlohmann_json::nlohmann_json)
