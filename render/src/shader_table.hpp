#pragma once
// The table of embedded shaders, generated at build time from render/shaders/*.glsl.

#include <cstddef>
#include <string_view>

namespace herd::render::detail {

/// One embedded .glsl file.
struct EmbeddedShader {
  std::string_view name;    ///< file name, e.g. "blit.frag.glsl"
  std::string_view source;  ///< file contents
};

/// The table, sorted by name (embedded_shader_count() entries).
const EmbeddedShader* embedded_shaders();
std::size_t embedded_shader_count();

}  // namespace herd::render::detail
