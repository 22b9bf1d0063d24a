#pragma once
// Shaders: the .glsl files of render/shaders/ are embedded in the binary at build time and looked
// up by file name. The file name gives the stage: NAME.vert.glsl, NAME.frag.glsl, NAME.geom.glsl,
// NAME.comp.glsl; any other *.glsl is a library meant for `#include "other.glsl"` (one level of
// text substitution per line, nested includes allowed, each file included at most once).
// Every source starts with its own `#version` line; `defines` text is inserted right after it.
// Compile and link errors come back as an Error naming the shader file(s) with the driver's log.

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"

namespace herd::render {

/// A shader stage.
enum class ShaderStage : std::uint8_t { vertex, fragment, geometry, compute };

/// The embedded source of render/shaders/`file_name` (e.g. "blit.frag.glsl"), or nullopt.
[[nodiscard]] std::optional<std::string_view> embedded_shader(std::string_view file_name);

/// The file names of every embedded shader, sorted.
[[nodiscard]] std::vector<std::string_view> embedded_shader_names();

/// The stage a file name declares (".vert.glsl" → vertex, ...); an Error for a library file.
[[nodiscard]] Result<ShaderStage> shader_stage_of(std::string_view file_name);

/// The embedded source of `file_name` with its `#include`s expanded and `defines` inserted
/// after the `#version` line; an Error for an unknown file or include.
[[nodiscard]] Result<std::string> preprocess_shader(std::string_view file_name,
                                                    std::string_view defines = {});

/// Compiles `source` as `stage`; errors read "NAME: compile error: <driver log>".
[[nodiscard]] Result<gl::Shader> compile_shader_source(std::string_view name, ShaderStage stage,
                                                       std::string_view source);

/// Compiles the embedded file `file_name` (stage from its name) with optional `defines`.
[[nodiscard]] Result<gl::Shader> compile_shader(std::string_view file_name, std::string_view defines = {});

/// Links compiled shaders into a program; errors read "NAME: link error: <driver log>".
[[nodiscard]] Result<gl::Program> link_program(std::string_view name, std::span<const gl::Shader> shaders);

/// Compiles and links embedded files, e.g. build_program({"fullscreen.vert.glsl",
/// "blit.frag.glsl"}); errors name the failing file, a link error names them all ("a + b").
[[nodiscard]] Result<gl::Program> build_program(std::initializer_list<std::string_view> file_names,
                                                std::string_view defines = {});
/// Same, from a span of file names.
[[nodiscard]] Result<gl::Program> build_program(std::span<const std::string_view> file_names,
                                                std::string_view defines = {});

}  // namespace herd::render
