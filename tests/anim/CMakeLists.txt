# herd::anim tests, one file per source.
herd_test_executable(herd_anim_tests
  SOURCES
    skeleton_test.cpp
    clip_test.cpp
    sampling_job_test.cpp
    local_to_model_job_test.cpp
    skinning_palette_job_test.cpp
    skeleton_modifier_test.cpp
    locomotion_test.cpp
    gait_test.cpp
    foot_lock_test.cpp
    coat_atlas_test.cpp
    horse_walk_test.cpp
    baked_clip_test.cpp
    crowd_palette_job_test.cpp
    image_io_test.cpp
    gltf_load_test.cpp
    gltf_save_test.cpp
    model_queries_test.cpp
    levels_test.cpp
    uv_raster_test.cpp
    horse_coat_test.cpp
    horse_skeleton_test.cpp horse_mesh_test.cpp horse_uv_atlas_test.cpp horse_preview_test.cpp horse_test.cpp preview_test.cpp
  LIBS herd::anim
)
if(HERD_FOX_MODEL)
  target_compile_definitions(herd_anim_tests PRIVATE HERD_FOX_MODEL="${HERD_FOX_MODEL}")
endif()

# `herd horse`: the built-in horse passes the Khronos glTF validator (registered when node and the
# validator from tools/gltf-validator are installed), and a bad --out fails cleanly.
if(TARGET herd)
  find_program(HERD_NODE node)
  set(herd_gltf_validator ${PROJECT_SOURCE_DIR}/tools/gltf-validator)
  if(HERD_NODE AND EXISTS ${herd_gltf_validator}/node_modules/gltf-validator/package.json)
    add_test(NAME herd_horse_gltf_validator
             COMMAND ${CMAKE_COMMAND} -DMODE=validate -DHERD=$<TARGET_FILE:herd> -DNODE=${HERD_NODE}
                     -DVALIDATE=${herd_gltf_validator}/validate.js -DOUT=${CMAKE_CURRENT_BINARY_DIR}/herd_horse.glb
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/horse_command.cmake)
    set_tests_properties(herd_horse_gltf_validator PROPERTIES TIMEOUT 120)
  endif()
  add_test(NAME herd_horse_bad_out
           COMMAND ${CMAKE_COMMAND} -DMODE=bad_out -DHERD=$<TARGET_FILE:herd> -DOUT=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/horse_command.cmake)
  set_tests_properties(herd_horse_bad_out PROPERTIES TIMEOUT 60)
endif()
