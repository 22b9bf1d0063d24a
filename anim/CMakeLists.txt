# herd::anim — skeletons, clips, jobs, skeleton modifiers, glTF I/O, the built-in horse.
# Depends on nothing else of ours.
find_package(glm REQUIRED)
herd_config_dependency(glm)
find_package(TinyGLTF REQUIRED)
herd_config_dependency(TinyGLTF)
find_package(meshoptimizer REQUIRED)
herd_config_dependency(meshoptimizer)
herd_pkg_config(OpenImageIO)  # see cmake/herd_module.cmake for why pkg-config
herd_pkg_config(libpng)       # PNG decoding with herd's own error handlers (image_io.cpp)

herd_module(anim)
target_sources(herd_anim PRIVATE
  src/horse_skeleton.cpp src/horse_mesh.cpp src/uv_atlas.cpp src/preview.cpp src/horse.cpp
  src/skeleton.cpp
  src/clip.cpp
  src/sampling_job.cpp
  src/local_to_model_job.cpp
  src/skinning_palette_job.cpp
  src/skeleton_modifier.cpp
  src/locomotion.cpp
  src/gait.cpp
  src/foot_lock.cpp
  src/horse_walk.cpp
  src/baked_clip.cpp
  src/crowd_palette_job.cpp
  src/uv_raster.cpp
  src/horse_coat.cpp
  src/image_io.cpp
  src/file_bytes.cpp
  src/gltf_load.cpp
  src/gltf_save.cpp
  src/model_queries.cpp
  src/coat_atlas.cpp
  src/levels.cpp
)
target_link_libraries(herd_anim PUBLIC glm::glm)
target_link_libraries(herd_anim PRIVATE TinyGLTF::TinyGLTF PkgConfig::OpenImageIO PkgConfig::libpng meshoptimizer::meshoptimizer)

# The herd's per-frame hot loop: -O3 lets GCC vectorise the per-joint matrix products that -O2
# leaves scalar (bench/anim, 10,000 horses: 3.96 ms a frame at -O2, 2.74 ms at -O3).
set_source_files_properties(src/crowd_palette_job.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")
