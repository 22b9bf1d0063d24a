# The `herd` executable and the scenes it runs. Each folder is a small library, apart from the
# command line that drives it:
#   output/   files and folders that appear only once complete, stopping
#             on SIGINT/SIGTERM, the progress bar, the report pieces the
#             scenes share                                                  herd_scene_output
#   plot/     herd's bitmap font and its line charts                        herd_plot
#   parade/   the parade: options, model, stage, coat memory, frame times,
#             images, the report (stats.json) and the loop                  herd_parade
#   vary/     herd vary's loop, one horse's files (shape, walk clip, GLB
#             model), its report                                            herd_vary
#   soak/     the memory soak: the runs, summary and verdict, its report
#             (samples.csv, summary.json), its plot (soak.png)              herd_soak
#   studio/   herd studio: its state, scripts, the horse on its turntable,
#             the Dear ImGui panels and the loop                            herd_studio
#   commands/ the command line: parsing, the table of commands, one
#             command_NAME.cpp each, main()                                 herd_cli, herd
find_package(nlohmann_json REQUIRED)

# One static library per scene folder; its headers are included by name ("parade.hpp").
function(herd_scene_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(${name} PUBLIC cxx_std_20)
  herd_warnings(${name})
endfunction()

add_subdirectory(output)
add_subdirectory(plot)
add_subdirectory(parade)
add_subdirectory(vary)
add_subdirectory(soak)
add_subdirectory(studio)
add_subdirectory(commands)
