# herd::render — GL contexts, GL objects, shaders, resource manager, texture variation passes.
# Depends on herd::anim. Only this folder includes GL, EGL and GLFW headers; the platform layer
# (EGL headless, GLFW window) lives in src/platform/.
find_package(PkgConfig REQUIRED)
# GLOBAL: render's tests check GL state directly.
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET GLOBAL epoxy)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(glfw3 3.3 REQUIRED)
herd_pkg_config(OpenImageIO)  # see cmake/herd_module.cmake for why pkg-config

herd_module(render)
target_sources(herd_render PRIVATE
  src/log.cpp
  src/gl.cpp
  src/shader.cpp
  src/resource_manager.cpp
  src/image_io.cpp
  src/view_input.cpp
  src/platform/gl_setup.cpp
  src/platform/egl_context.cpp
  src/platform/glfw_window.cpp
  src/noise.cpp
  src/uv_mesh.cpp
  src/procedural_pass.cpp
  src/tile_set.cpp
  src/colour_filter.cpp
  src/texture_blender.cpp
  src/dilation_pass.cpp
  src/mipmap_pass.cpp
  src/coat_plan.cpp
  src/coat_encoder.cpp
  src/texture_variator.cpp
  src/crowd_renderer.cpp
  src/line_overlay.cpp
  src/driver_memory.cpp
)
# herd::anim's headers (Image, Result) appear in ours; the GL libraries stay implementation
# details but a static library still needs them at the consumer's link.
target_link_libraries(herd_render
  PUBLIC herd::anim
  PRIVATE PkgConfig::epoxy OpenGL::EGL glfw PkgConfig::OpenImageIO)
target_include_directories(herd_render PRIVATE src)

# Consumers of the installed package re-find what the exported static library links.
herd_config_dependency(PkgConfig)
set_property(GLOBAL APPEND PROPERTY HERD_CONFIG_DEPENDENCIES
  "pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)")
herd_config_dependency(OpenGL COMPONENTS EGL)
herd_config_dependency(glfw3 3.3)

# Shaders: every render/shaders/*.glsl is embedded in the binary, looked up by file name.
# Adding a shader = adding the file (the glob re-runs on build).
file(GLOB herd_render_shaders CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl)
list(SORT herd_render_shaders)
set(herd_render_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
# The list of shaders as a file that changes only when the list does: a removed shader must
# leave the embedded set too, which the shaders alone (newer or not) would not trigger.
list(JOIN herd_render_shaders "\n" herd_render_shader_names)
set(herd_render_shader_list ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.list)
file(CONFIGURE OUTPUT ${herd_render_shader_list} CONTENT "${herd_render_shader_names}\n")
add_custom_command(
  OUTPUT ${herd_render_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${herd_render_embedded}
          -DSHADER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${herd_render_shaders} ${herd_render_shader_list} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding render shaders"
  VERBATIM)
target_sources(herd_render PRIVATE ${herd_render_embedded})
