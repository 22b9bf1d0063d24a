# One test source per line: each command appends its own.
herd_test_executable(herd_scenes_tests
  SOURCES
    cli_test.cpp
    command_info_test.cpp
    output_file_test.cpp
    soak_test.cpp
    plot_test.cpp
    font_test.cpp
    coat_memory_test.cpp
    orbit_test.cpp
    field_levels_test.cpp
    parade_test.cpp
    vary_test.cpp
    studio_state_test.cpp
  LIBS herd_cli
)
target_compile_definitions(herd_scenes_tests PRIVATE HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(HERD_FOX_MODEL)
  target_compile_definitions(herd_scenes_tests PRIVATE HERD_FOX_MODEL="${HERD_FOX_MODEL}")
endif()

# What the picture checks read of a PNG (check_png.cmake).
add_executable(herd_png_probe png_probe.cpp)
target_link_libraries(herd_png_probe PRIVATE herd::render)
herd_warnings(herd_png_probe)
# A run's exit status and output together (expect_run.cmake): PASS_REGULAR_EXPRESSION alone
# passes whatever the status, and WILL_FAIL takes any failure, a crash included.
set(herd_expect_run ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set(herd_check_png -DPROBE=$<TARGET_FILE:herd_png_probe> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_png.cmake)

# The real executable, as scripts call it.
add_test(NAME herd.help COMMAND herd --help)
set_tests_properties(herd.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: herd COMMAND" TIMEOUT 30)
add_test(NAME herd.version COMMAND herd --version)
set_tests_properties(herd.version PROPERTIES PASS_REGULAR_EXPRESSION "herd ${PROJECT_VERSION}" TIMEOUT 30)
add_test(NAME herd.unknown_command
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:herd>;trot" -DSTATUS=2
                 "-DSTDERR=^herd: unknown command 'trot' \\(see 'herd --help'\\)\n$" -P ${herd_expect_run})
set_tests_properties(herd.unknown_command PROPERTIES TIMEOUT 30)

# `herd info` on a good model (the built-in horse, written first), as text and JSON, and on
# missing, truncated and corrupt files: each failure exits 1 with one "herd info: FILE: ..." line.
set(herd_info_dir ${CMAKE_CURRENT_BINARY_DIR}/info)
file(MAKE_DIRECTORY ${herd_info_dir})
file(WRITE ${herd_info_dir}/truncated.glb "glTF")
file(WRITE ${herd_info_dir}/corrupt.glb "glTFnot a binary glTF at all")
file(WRITE ${herd_info_dir}/broken.gltf "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [")
add_test(NAME herd.info.setup COMMAND herd horse --out ${herd_info_dir}/horse.glb)
set_tests_properties(herd.info.setup PROPERTIES FIXTURES_SETUP herd_info_model TIMEOUT 120)
add_test(NAME herd.info.text COMMAND herd info ${herd_info_dir}/horse.glb)
set_tests_properties(herd.info.text PROPERTIES FIXTURES_REQUIRED herd_info_model TIMEOUT 60
  PASS_REGULAR_EXPRESSION "joints: 48 \\(root root\\)\n  root pelvis spine_1.*units: metres.*clips: 1\n  [^:]+: 1.083 s, 130 frames at 120 fps[^\n]*\n    locomotion: root motion, forward \\+z, [0-9.]+ m/s, stride [0-9.]+ m, ground [-0-9.]+ m\n    duty factors: hoof_fl [0-9.]+ hoof_fr [0-9.]+ hoof_hl [0-9.]+ hoof_hr [0-9.]+\n")
add_test(NAME herd.info.json COMMAND herd info --json ${herd_info_dir}/horse.glb)
set_tests_properties(herd.info.json PROPERTIES FIXTURES_REQUIRED herd_info_model TIMEOUT 60
  PASS_REGULAR_EXPRESSION "\"frames\": 130,.*\"locomotion\": {\n *\"duty_factors\": {\n *\"hoof_fl\": [0-9.]+,\n *\"hoof_fr\": [0-9.]+,\n *\"hoof_hl\": [0-9.]+,\n *\"hoof_hr\": [0-9.]+\n *},\n *\"forward\": \"\\+z\",.*\"root_motion\": true,\n *\"sliding_m\": [0-9.]+,\n *\"speed_mps\": [0-9.]+,\n *\"stride_m\": [0-9.]+,.*\"joints\": {\n *\"count\": 48,")
# Each primitive's levels of detail: level 0 (the full mesh, no error) and the four simplified
# levels, in text and in JSON.
add_test(NAME herd.info.levels COMMAND herd info ${herd_info_dir}/horse.glb)
set_tests_properties(herd.info.levels PROPERTIES FIXTURES_REQUIRED herd_info_model TIMEOUT 60
  PASS_REGULAR_EXPRESSION "primitive 0 levels: [0-9]+ tris/[0-9]+ verts/0 m(, [0-9]+ tris/[0-9]+ verts/[0-9.e-]+ m)(, [0-9]+ tris/[0-9]+ verts/[0-9.e-]+ m)(, [0-9]+ tris/[0-9]+ verts/[0-9.e-]+ m)(, [0-9]+ tris/[0-9]+ verts/[0-9.e-]+ m)\n")
add_test(NAME herd.info.levels_json COMMAND herd info --json ${herd_info_dir}/horse.glb)
set_tests_properties(herd.info.levels_json PROPERTIES FIXTURES_REQUIRED herd_info_model TIMEOUT 60
  PASS_REGULAR_EXPRESSION "\"levels\": \\[\n *{\n *\"levels\": \\[\n *{\n *\"error_m\": 0.0,\n *\"triangles\": [0-9]+,")
if(HERD_FOX_MODEL)
  # The Fox's clips walk in place; herd finds its units, its root and each clip's locomotion, and
  # its Walk's paws, which slide several centimetres as authored, held within one with foot locking.
  add_test(NAME herd.info.fox COMMAND herd info ${HERD_FOX_MODEL})
  set_tests_properties(herd.info.fox PROPERTIES TIMEOUT 60
    PASS_REGULAR_EXPRESSION "joints: 24 \\(root _rootJoint\\).*units: centimetres.*Survey: [^\n]*\n    locomotion: in place, stands,.*Walk: [^\n]*\n    locomotion: in place, forward \\+z, 1\\.[0-9]+ m/s, stride 0\\.[0-9]+ m[^\n]*\n    duty factors: b_LeftFoot02_018 0\\.[0-9]+ b_LeftHand_011 0\\.[0-9]+ b_RightFoot02_022 0\\.[0-9]+ b_RightHand_08 0\\.[0-9]+\n    foot sliding per contact: [4-7]\\.[0-9] cm as authored, 0\\.[0-9] cm as herd walks it \\(feet held on the ground\\)\n")
endif()
add_test(NAME herd.info.ok_exit COMMAND herd info ${herd_info_dir}/horse.glb)
set_tests_properties(herd.info.ok_exit PROPERTIES FIXTURES_REQUIRED herd_info_model TIMEOUT 60)
foreach(bad missing truncated corrupt broken)
  if(bad STREQUAL "missing")
    set(file ${herd_info_dir}/missing.glb)
    set(reason "cannot open")
  elseif(bad STREQUAL "truncated")
    set(file ${herd_info_dir}/truncated.glb)
    set(reason "truncated GLB header \\(4 bytes, 12 needed\\)")
  elseif(bad STREQUAL "corrupt")
    set(file ${herd_info_dir}/corrupt.glb)
    set(reason "GLB version [0-9]+ \\(2 expected\\)")
  else()
    set(file ${herd_info_dir}/broken.gltf)
    set(reason "malformed glTF")
  endif()
  add_test(NAME herd.info.${bad}
           COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:herd>;info;${file}" -DSTATUS=1
                   "-DSTDERR=^herd info: [^\n]*${bad}[^\n]*: ${reason}[^\n]*\n$" -P ${herd_expect_run})
  set_tests_properties(herd.info.${bad} PROPERTIES TIMEOUT 30)
endforeach()

# `herd soak`: a short real soak (5 s with variations off, 5 s on, fixed by --seconds whatever the
# build) that must run to its verdict line (PASS or FAIL: on a loaded llvmpipe machine the verdict
# fails, see the soak's report), the files it writes, and its usage and I/O errors.
set(herd_soak_dir ${CMAKE_CURRENT_BINARY_DIR}/soak)
add_test(NAME herd.soak.short
         COMMAND herd soak --seconds 10 --horses 9 --recycle-rate 6 --texture-size 128 --coat-format bc1
                 --status-every 2 --out ${herd_soak_dir})
set_tests_properties(herd.soak.short PROPERTIES FIXTURES_SETUP herd_soak_output TIMEOUT 600
  PASS_REGULAR_EXPRESSION "herd soak: built-in horse walks its clip 'walk'\n.*herd soak: variations_on: [2-4] s of 5 s, [0-9]+ frames, [0-9]+ recycles, rss [0-9.]+ MB\n.*herd soak: wrote [^\n]*summary.json\nherd soak: (PASS|FAIL) off: rss [^\n]* \\| on: rss [^\n]* \\| per horse: [^\n]*\n$")
add_test(NAME herd.soak.csv COMMAND ${CMAKE_COMMAND} -E cat ${herd_soak_dir}/samples.csv)
set_tests_properties(herd.soak.csv PROPERTIES FIXTURES_REQUIRED herd_soak_output TIMEOUT 30
  PASS_REGULAR_EXPRESSION "^run,seconds,frame,gl_textures,[^\n]*,variations,filter_programs\nvariations_off,0[.][0-9]+,.*\nvariations_on,")
add_test(NAME herd.soak.summary COMMAND ${CMAKE_COMMAND} -E cat ${herd_soak_dir}/summary.json)
set_tests_properties(herd.soak.summary PROPERTIES FIXTURES_REQUIRED herd_soak_output TIMEOUT 30
  PASS_REGULAR_EXPRESSION "\"memory_per_horse\": {.*\"pass\": (true|false),.*\"variations_on\": {.*\"filter_programs\": {.*\"llvmpipe_threads\": \"0\".*\"verdict\": \"herd soak: ")
# The coats were BC1, 8 bytes a block: 128² with mips is 1,367 blocks.
add_test(NAME herd.soak.summary_coat_format COMMAND ${CMAKE_COMMAND} -E cat ${herd_soak_dir}/summary.json)
set_tests_properties(herd.soak.summary_coat_format PROPERTIES FIXTURES_REQUIRED herd_soak_output TIMEOUT 30
  PASS_REGULAR_EXPRESSION "\"coat_format\": \"bc1\",.*\"layer_bytes\": 10936[.]0")
# The plot: 1600 x 720 RGBA with the host RSS line (its colour) inside each panel's plot area.
add_test(NAME herd.soak.plot
         COMMAND ${CMAKE_COMMAND} -DFILE=${herd_soak_dir}/soak.png -DSIZE=1600x720x4
                 "-DQUERIES=62;90;770;605;31;119;180;845;90;1545;605;31;119;180" ${herd_check_png})
set_tests_properties(herd.soak.plot PROPERTIES FIXTURES_REQUIRED herd_soak_output TIMEOUT 30)
add_test(NAME herd.soak.no_seconds
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:herd>;soak;--horses;3;--out;${herd_soak_dir}-unused" -DSTATUS=2
                 "-DSTDERR=^herd soak: --seconds is required[^\n]*\n$" -DABSENT=${herd_soak_dir}-unused
                 -P ${herd_expect_run})
set_tests_properties(herd.soak.no_seconds PROPERTIES TIMEOUT 30)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/soak_not_a_folder "a file where the output folder should be")
add_test(NAME herd.soak.bad_out
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:herd>;soak;--seconds;2;--out;${CMAKE_CURRENT_BINARY_DIR}/soak_not_a_folder"
                 -DSTATUS=1 "-DSTDERR=^herd soak: [^\n]*soak_not_a_folder: exists and is not a folder\n$"
                 -P ${herd_expect_run})
set_tests_properties(herd.soak.bad_out PROPERTIES TIMEOUT 30)
# A bad --lp-threads: one line, exit 2, and no output folder made.
add_test(NAME herd.soak.bad_threads
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:herd> -DOUT=${herd_soak_dir}-bad-threads
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/soak_bad_threads.cmake)
set_tests_properties(herd.soak.bad_threads PROPERTIES TIMEOUT 30
  PASS_REGULAR_EXPRESSION "herd soak: --lp-threads: expected an integer from -1 to 64, got '99'[^\n]*\n+exit 2, no folder")

# `herd parade`: 60 headless frames with stats.json (smaller frames and coats than the default so
# the run stays short; two simulated seconds a frame, so horses cross the edge and come back as
# new ones), the same seed giving the same frame twice and another seed another, and
# a bad recipe and a bad model: each exits 1 with one "herd parade: FILE: ..." line and leaves no
# output folder.
set(herd_parade_dir ${CMAKE_CURRENT_BINARY_DIR}/parade)
file(MAKE_DIRECTORY ${herd_parade_dir})
file(WRITE ${herd_parade_dir}/bad_recipe.json "{\"version\": 1, \"subsystems\": [")
file(WRITE ${herd_parade_dir}/bad_model.glb "glTFnot a binary glTF at all")
add_test(NAME herd.parade.headless_60
         COMMAND herd parade --headless --frames 60 --size 640x360 --texture-size 256 --time-scale 60
                 --out ${herd_parade_dir}/frames)
set_tests_properties(herd.parade.headless_60 PROPERTIES FIXTURES_SETUP herd_parade_frames TIMEOUT 300
  PASS_REGULAR_EXPRESSION "herd parade: wrote 60 frames and stats.json to [^\n]*frames\n$")
add_test(NAME herd.parade.stats COMMAND ${CMAKE_COMMAND} -E cat ${herd_parade_dir}/frames/stats.json)
set_tests_properties(herd.parade.stats PROPERTIES FIXTURES_REQUIRED herd_parade_frames TIMEOUT 30
  PASS_REGULAR_EXPRESSION "\"frame_ms\": {[^}]*\"median\": [0-9.e+-]+,[^}]*\"p99\": [0-9.e+-]+.*\"frames\": 60,.*\"recycles\": [1-9][0-9]*,.*\"texture_memory\": {.*\"classes\": \\[.*\"size\": 256.*\"total_bytes\": [1-9][0-9]*.*\"variations_generated\": [1-9][0-9]*")
# The last frame: the requested size, and not the first frame (the horses walked).
add_test(NAME herd.parade.last_frame
         COMMAND ${CMAKE_COMMAND} -DFILE=${herd_parade_dir}/frames/frame_00059.png -DSIZE=640x360x4
                 -DDIFFERS=${herd_parade_dir}/frames/frame_00000.png ${herd_check_png})
set_tests_properties(herd.parade.last_frame PROPERTIES FIXTURES_REQUIRED herd_parade_frames TIMEOUT 30)
foreach(run a b c)
  set(seed 3)
  if(run STREQUAL "c")
    set(seed 4)
  endif()
  add_test(NAME herd.parade.seed_${run}
           COMMAND herd parade --headless --quiet --frames 8 --size 320x180 --texture-size 128 --horses 4
                   --seed ${seed} --out ${herd_parade_dir}/seed_${run})
  set_tests_properties(herd.parade.seed_${run} PROPERTIES FIXTURES_SETUP herd_parade_seeds TIMEOUT 120)
endforeach()
add_test(NAME herd.parade.same_seed_same_frame
         COMMAND ${CMAKE_COMMAND} -E compare_files ${herd_parade_dir}/seed_a/frame_00007.png
                 ${herd_parade_dir}/seed_b/frame_00007.png)
set_tests_properties(herd.parade.same_seed_same_frame PROPERTIES FIXTURES_REQUIRED herd_parade_seeds TIMEOUT 30)
add_test(NAME herd.parade.other_seed_other_frame
         COMMAND ${CMAKE_COMMAND} -E compare_files ${herd_parade_dir}/seed_a/frame_00007.png
                 ${herd_parade_dir}/seed_c/frame_00007.png)
set_tests_properties(herd.parade.other_seed_other_frame PROPERTIES FIXTURES_REQUIRED herd_parade_seeds
  WILL_FAIL TRUE TIMEOUT 30)
# The field view (issue 17): its 1,000 horses by default for five frames, every one drawn or
# culled at some level; the same seed twice gives the same frame.
add_test(NAME herd.parade.field_1000
         COMMAND ${CMAKE_COMMAND}
                 "-DCMD=$<TARGET_FILE:herd>;parade;--headless;--view;field;--frames;5;--out;${herd_parade_dir}/field"
                 -DSTATUS=0
                 "-DSTDOUT=^herd parade: 1000 horses, headless, 1280x720[^\n]*\n.*herd parade: done, frame 5: [^\n]*\nherd parade: wrote 5 frames and stats.json to [^\n]*field\n$"
                 -P ${herd_expect_run})
set_tests_properties(herd.parade.field_1000 PROPERTIES FIXTURES_SETUP herd_parade_field TIMEOUT 600)
add_test(NAME herd.parade.field_stats COMMAND ${CMAKE_COMMAND} -E cat ${herd_parade_dir}/field/stats.json)
set_tests_properties(herd.parade.field_stats PROPERTIES FIXTURES_REQUIRED herd_parade_field TIMEOUT 30
  PASS_REGULAR_EXPRESSION "\"last_frame\": {[ \n]*\"culled\": [0-9]+,[ \n]*\"drawn_per_level\": \[[ \n0-9,]*[1-9].*\"view\": \"field\"")
foreach(run a b)
  add_test(NAME herd.parade.field_seed_${run}
           COMMAND herd parade --headless --quiet --view field --horses 60 --frames 2 --size 320x180
                   --texture-size 64 --seed 9 --out ${herd_parade_dir}/field_seed_${run})
  set_tests_properties(herd.parade.field_seed_${run} PROPERTIES FIXTURES_SETUP herd_parade_field_seeds TIMEOUT 120)
endforeach()
add_test(NAME herd.parade.field_same_seed_same_frame
         COMMAND ${CMAKE_COMMAND} -E compare_files ${herd_parade_dir}/field_seed_a/frame_00001.png
                 ${herd_parade_dir}/field_seed_b/frame_00001.png)
set_tests_properties(herd.parade.field_same_seed_same_frame PROPERTIES FIXTURES_REQUIRED herd_parade_field_seeds
  TIMEOUT 30)
foreach(bad recipe model)
  if(bad STREQUAL "recipe")
    set(args --recipe ${herd_parade_dir}/bad_recipe.json)
    set(reason "bad_recipe.json:[0-9]+:[0-9]+: parse error")
  else()
    set(args --model ${herd_parade_dir}/bad_model.glb)
    set(reason "bad_model.glb: GLB version [0-9]+ \\(2 expected\\)")
  endif()
  add_test(NAME herd.parade.bad_${bad}
           COMMAND ${CMAKE_COMMAND}
                   "-DCMD=$<TARGET_FILE:herd>;parade;--headless;--frames;2;--out;${herd_parade_dir}/bad_${bad};${args}"
                   -DSTATUS=1 "-DSTDERR=^herd parade: [^\n]*${reason}[^\n]*\n$"
                   -DABSENT=${herd_parade_dir}/bad_${bad} -P ${herd_expect_run})
  set_tests_properties(herd.parade.bad_${bad} PROPERTIES TIMEOUT 60)
endforeach()
add_test(NAME herd.parade.bad_size
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:herd>;parade;--headless;--frames;1;--size;0x720" -DSTATUS=2
                 "-DSTDERR=^herd parade: --size: size 0x720: each side must be 1 to 16384 \\(see 'herd parade --help'\\)\n$"
                 -P ${herd_expect_run})
set_tests_properties(herd.parade.bad_size PROPERTIES TIMEOUT 30)

# `herd vary`: two horses at 256 px as scripts run it (files and report checked), one of its GLBs
# through the Khronos glTF validator when node and the validator from tools/gltf-validator are
# installed, and failures that exit 1 (bad recipe, bad model) or 2 (usage) writing nothing.
set(herd_vary_dir ${CMAKE_CURRENT_BINARY_DIR}/vary)
set(herd_vary_script ${CMAKE_CURRENT_SOURCE_DIR}/vary_command.cmake)
file(MAKE_DIRECTORY ${herd_vary_dir})
file(WRITE ${herd_vary_dir}/bad_recipe.json "{\"version\": 1, \"name\": }")
file(WRITE ${herd_vary_dir}/bad_model.glb "glTFnot a binary glTF at all")
add_test(NAME herd.vary.two_horses
         COMMAND ${CMAKE_COMMAND} -DMODE=run -DHERD=$<TARGET_FILE:herd> "-DARGS=--count;2;--texture-size;256"
                 -DCOUNT=2 -DOUT=${herd_vary_dir}/two -P ${herd_vary_script})
set_tests_properties(herd.vary.two_horses PROPERTIES FIXTURES_SETUP herd_vary_files TIMEOUT 120)
find_program(HERD_NODE node)
set(herd_gltf_validator ${PROJECT_SOURCE_DIR}/tools/gltf-validator)
# Test NAME: the GLB FILE that the fixture FIXTURE's vary run wrote passes the validator (when
# node and the validator are installed).
function(herd_validate_vary_glb name file fixture)
  if(HERD_NODE AND EXISTS ${herd_gltf_validator}/node_modules/gltf-validator/package.json)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DMODE=validate -DNODE=${HERD_NODE} -DVALIDATE=${herd_gltf_validator}/validate.js
                     -DFILE=${file} -P ${herd_vary_script})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${fixture} TIMEOUT 120)
  endif()
endfunction()
herd_validate_vary_glb(herd.vary.gltf_validator ${herd_vary_dir}/two/horse_0001.glb herd_vary_files)
if(HERD_FOX_MODEL)
  # A fox of the shipped recipe, its walk with the paws held on the ground, also passes.
  add_test(NAME herd.vary.fox
           COMMAND ${CMAKE_COMMAND} -DMODE=run -DHERD=$<TARGET_FILE:herd>
                   "-DARGS=--count;1;--texture-size;64;--model;${HERD_FOX_MODEL};--recipe;${PROJECT_SOURCE_DIR}/systems/recipes/fox.json"
                   -DCOUNT=1 -DOUT=${herd_vary_dir}/fox -P ${herd_vary_script})
  set_tests_properties(herd.vary.fox PROPERTIES FIXTURES_SETUP herd_vary_fox TIMEOUT 120)
  herd_validate_vary_glb(herd.vary.fox_gltf_validator ${herd_vary_dir}/fox/horse_0000.glb herd_vary_fox)
endif()
foreach(bad recipe model count)
  if(bad STREQUAL "recipe")
    set(args "--count;2;--recipe;${herd_vary_dir}/bad_recipe.json")
    set(status 1)
    set(reason "herd vary: [^:]*bad_recipe.json:1:[0-9]+: parse error")
  elseif(bad STREQUAL "model")
    set(args "--count;2;--model;${herd_vary_dir}/bad_model.glb")
    set(status 1)
    set(reason "herd vary: [^:]*bad_model.glb: GLB version [0-9]+ \\(2 expected\\)")
  else()
    set(args "--count;0")
    set(status 2)
    set(reason "herd vary: --count: expected an integer from 1")
  endif()
  add_test(NAME herd.vary.bad_${bad}
           COMMAND ${CMAKE_COMMAND} -DMODE=fail -DHERD=$<TARGET_FILE:herd> "-DARGS=${args}" -DSTATUS=${status}
                   "-DMESSAGE=${reason}" -DOUT=${herd_vary_dir}/bad_${bad} -P ${herd_vary_script})
  set_tests_properties(herd.vary.bad_${bad} PROPERTIES TIMEOUT 60)
endforeach()
# The windowed parade under a virtual X server: asked for, and found by the automatic mode. Both
# run under LeakSanitizer in the sanitizer build, with no suppressions (the window keeps Mesa's
# driver loaded there; render/src/platform/glfw_window.cpp says why).
find_program(HERD_XVFB_RUN xvfb-run)
if(HERD_XVFB_RUN)
  # Each must end well: exit 0 after the line printed when the frames are done.
  add_test(NAME herd.parade.window_under_xvfb
           COMMAND ${CMAKE_COMMAND}
                   "-DCMD=${HERD_XVFB_RUN};-a;$<TARGET_FILE:herd>;parade;--window;--frames;5;--size;320x180;--texture-size;128;--horses;3;--out;${herd_parade_dir}/window"
                   -DSTATUS=0
                   "-DSTDOUT=^herd parade: 3 horses, window, 320x180[^\n]*\n.*herd parade: done, frame 5: [^\n]*\nherd parade: wrote 5 frames and stats.json to [^\n]*window\n$"
                   -P ${herd_expect_run})
  set_tests_properties(herd.parade.window_under_xvfb PROPERTIES TIMEOUT 120)
  add_test(NAME herd.parade.auto_under_xvfb
           COMMAND ${CMAKE_COMMAND}
                   "-DCMD=${HERD_XVFB_RUN};-a;$<TARGET_FILE:herd>;parade;--frames;3;--size;320x180;--texture-size;128;--horses;3"
                   -DSTATUS=0 "-DSTDOUT=^herd parade: 3 horses, window, 320x180[^\n]*\n.*herd parade: done, frame 3: [^\n]*\n$"
                   -P ${herd_expect_run})
  set_tests_properties(herd.parade.auto_under_xvfb PROPERTIES TIMEOUT 120)
  # The mouse camera, dragged and zoomed by xdotool (scripts/setup.sh installs it).
  find_program(HERD_XDOTOOL xdotool)
  if(HERD_XDOTOOL)
    add_test(NAME herd.parade.mouse_camera_under_xvfb
             COMMAND ${HERD_XVFB_RUN} -a sh ${CMAKE_CURRENT_SOURCE_DIR}/mouse_camera.sh $<TARGET_FILE:herd>
                     $<TARGET_FILE:herd_png_probe> ${herd_parade_dir}/mouse_camera)
    set_tests_properties(herd.parade.mouse_camera_under_xvfb PROPERTIES TIMEOUT 180
                         PASS_REGULAR_EXPRESSION "the mouse camera turned the view")
  else()
    message(STATUS "herd: xdotool not found, so the mouse camera's window test is not registered")
  endif()
endif()

# A run stopped half-way (SIGTERM, a full disk as RLIMIT_FSIZE) leaves no DIR.partial and DIR as it was.
foreach(run vary_signal vary_full parade_full)
  string(REPLACE "_" ";" name "${run}")
  list(JOIN name ".interrupted_" name)
  add_test(NAME herd.${name}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/interrupted_run.sh ${run} $<TARGET_FILE:herd>
                   ${CMAKE_CURRENT_BINARY_DIR}/interrupted_${run})
  set_tests_properties(herd.${name} PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "nothing left behind")
endforeach()

# `herd studio`: its command line, bad scripts (one error naming the line, exit 1, nothing
# written, no window opened), and under a virtual display the checks script
# (studio/checks.txt), whose screenshots, recipe, horse and stats herd_studio_window_tests
# examine; the exported horse also goes through the glTF validator.
set(herd_studio_dir ${CMAKE_CURRENT_BINARY_DIR}/studio)
file(MAKE_DIRECTORY ${herd_studio_dir})
add_test(NAME herd.studio.help COMMAND herd studio --help)
set_tests_properties(herd.studio.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: herd studio" TIMEOUT 30)
add_test(NAME herd.studio.stats_without_script
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:herd>;studio;--stats" -DSTATUS=2
                 "-DSTDERR=^herd studio: --stats: only with --script \\(see 'herd studio --help'\\)\n$"
                 -P ${herd_expect_run})
set_tests_properties(herd.studio.stats_without_script PROPERTIES TIMEOUT 30)
foreach(bad verb path domain recipe_domain)
  if(bad STREQUAL "verb")
    set(text "screenshot first.png\njump 3\n")
    set(reason "bad_verb.txt:2: unknown action 'jump'")
  elseif(bad STREQUAL "path")
    set(text "screenshot first.png\nset filter.lightnes 0.5\n")
    set(reason "bad_path.txt:2: filter.lightnes: no such control")
  elseif(bad STREQUAL "domain")
    set(text "# a comment\nscreenshot first.png\nset filter.lightness 1.5\n")
    set(reason "bad_domain.txt:3: filter.lightness: 1.5 is outside \\[-1, 1\\]")
  else()
    set(text "save_recipe r.json\nset /shape/height 0.9\n")
    set(reason "bad_recipe_domain.txt:2: parade.json: /shape/height: 0.9 is outside \\[-0.5, 0.5\\]")
  endif()
  file(WRITE ${herd_studio_dir}/bad_${bad}.txt "${text}")
  add_test(NAME herd.studio.bad_${bad}
           COMMAND ${CMAKE_COMMAND}
                   "-DCMD=$<TARGET_FILE:herd>;studio;--script;${herd_studio_dir}/bad_${bad}.txt;--out;${herd_studio_dir}/bad_${bad}"
                   -DSTATUS=1 "-DSTDERR=^herd studio: [^\n]*${reason}[^\n]*\n$" -DABSENT=${herd_studio_dir}/bad_${bad}
                   -P ${herd_expect_run})
  set_tests_properties(herd.studio.bad_${bad} PROPERTIES TIMEOUT 60)
endforeach()
if(HERD_XVFB_RUN)
  add_test(NAME herd.studio.checks
           COMMAND ${CMAKE_COMMAND}
                   "-DCMD=${HERD_XVFB_RUN};-a;$<TARGET_FILE:herd>;studio;--script;${CMAKE_CURRENT_SOURCE_DIR}/studio/checks.txt;--out;${herd_studio_dir}/checks;--size;960x540;--texture-size;256;--stats"
                   -DSTATUS=0 "-DSTDOUT=^herd studio: ran [^\n]*checks.txt: [0-9]+ frames, median [^\n]*\n$"
                   -DFRESH=${herd_studio_dir}/checks -P ${herd_expect_run})
  set_tests_properties(herd.studio.checks PROPERTIES FIXTURES_SETUP herd_studio_files TIMEOUT 300)
  add_executable(herd_studio_window_tests studio_window_test.cpp)
  target_link_libraries(herd_studio_window_tests PRIVATE herd_cli GTest::gtest GTest::gtest_main)
  target_compile_definitions(herd_studio_window_tests PRIVATE HERD_STUDIO_OUT="${herd_studio_dir}/checks")
  herd_warnings(herd_studio_window_tests)
  gtest_discover_tests(herd_studio_window_tests PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED herd_studio_files
                       DISCOVERY_TIMEOUT 60)
  herd_validate_vary_glb(herd.studio.gltf_validator ${herd_studio_dir}/checks/horse/horse.glb herd_studio_files)
  if(HERD_FOX_MODEL)
    # Any skinned glTF: the Fox with its recipe, shaped, filtered, shown with its bones, exported.
    add_test(NAME herd.studio.fox
             COMMAND ${CMAKE_COMMAND}
                     "-DCMD=${HERD_XVFB_RUN};-a;$<TARGET_FILE:herd>;studio;--model;${HERD_FOX_MODEL};--recipe;${PROJECT_SOURCE_DIR}/systems/recipes/fox.json;--script;${CMAKE_CURRENT_SOURCE_DIR}/studio/fox.txt;--out;${herd_studio_dir}/fox;--size;640x360;--texture-size;256"
                     -DSTATUS=0 "-DSTDOUT=^herd studio: ran [^\n]*fox.txt: [0-9]+ frames, [^\n]*\n$"
                     -DFRESH=${herd_studio_dir}/fox -P ${herd_expect_run})
    set_tests_properties(herd.studio.fox PROPERTIES FIXTURES_SETUP herd_studio_fox TIMEOUT 300)
    # The panels' background in their empty lower part, and the bones' yellow in the view.
    add_test(NAME herd.studio.fox_picture
             COMMAND ${CMAKE_COMMAND} -DFILE=${herd_studio_dir}/fox/fox.png -DSIZE=640x360x4
                     "-DQUERIES=0;300;400;360;14;14;14;400;0;640;360;255;217;0" ${herd_check_png})
    set_tests_properties(herd.studio.fox_picture PROPERTIES FIXTURES_REQUIRED herd_studio_fox TIMEOUT 60)
    herd_validate_vary_glb(herd.studio.fox_gltf_validator ${herd_studio_dir}/fox/fox/horse.glb herd_studio_fox)
  endif()
  # A real click on a slider and a drag in the view, through Dear ImGui's callbacks (xdotool).
  if(HERD_XDOTOOL)
    add_test(NAME herd.studio.mouse_under_xvfb
             COMMAND ${HERD_XVFB_RUN} -a sh ${CMAKE_CURRENT_SOURCE_DIR}/studio_mouse.sh $<TARGET_FILE:herd>
                     $<TARGET_FILE:herd_png_probe> ${herd_studio_dir}/mouse)
    set_tests_properties(herd.studio.mouse_under_xvfb PROPERTIES TIMEOUT 180
                         PASS_REGULAR_EXPRESSION "the Lightness slider lightened the horse and the drag turned the view")
  endif()
endif()
