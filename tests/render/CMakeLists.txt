# herd::render's tests. They render for real through EGL (llvmpipe here); none is skipped for
# lack of a GPU. Append new test files to SOURCES.

# Each public header compiled on its own, so none depends on what happens to be included first.
file(GLOB herd_render_public_headers CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/render/include/herd/render/*.hpp)
set(herd_render_header_tests "")
foreach(header IN LISTS herd_render_public_headers)
  get_filename_component(stem ${header} NAME_WE)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${stem}_header.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"herd/render/${stem}.hpp\"\n")
  list(APPEND herd_render_header_tests ${source})
endforeach()

herd_test_executable(herd_render_tests
  SOURCES
    log_test.cpp
    view_input_test.cpp
    context_test.cpp
    gl_test.cpp
    shader_test.cpp
    resource_manager_test.cpp
    image_io_test.cpp
    lsan_suppressions.cpp
    noise_test.cpp
    procedural_pass_test.cpp
    tile_set_test.cpp
    coat_plan_test.cpp
    coat_encoder_test.cpp
    colour_filter_test.cpp
    texture_blender_test.cpp
    dilation_pass_test.cpp
    mipmap_pass_test.cpp
    texture_variator_test.cpp
    crowd_renderer_test.cpp
    driver_memory_test.cpp
    ${herd_render_header_tests}
  LIBS herd::render PkgConfig::epoxy PkgConfig::OpenImageIO
  TIMEOUT 60)

# The window test again, under a virtual X server, so the windowed path is exercised too.
find_program(HERD_XVFB_RUN xvfb-run)
if(HERD_XVFB_RUN)
  add_test(NAME render.window_under_xvfb
           COMMAND ${HERD_XVFB_RUN} -a $<TARGET_FILE:herd_render_tests> --gtest_filter=Window.*)
  set_tests_properties(render.window_under_xvfb PROPERTIES TIMEOUT 60)
endif()
