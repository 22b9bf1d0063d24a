#include "herd/render/shader.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <string>

#include "shader_table.hpp"

namespace herd::render {
namespace {

constexpr std::string_view kIncludeDirective = "#include";

bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  return text;
}

GLenum gl_stage(ShaderStage stage) {
  switch (stage) {
    case ShaderStage::vertex:
      return GL_VERTEX_SHADER;
    case ShaderStage::fragment:
      return GL_FRAGMENT_SHADER;
    case ShaderStage::geometry:
      return GL_GEOMETRY_SHADER;
    case ShaderStage::compute:
      return GL_COMPUTE_SHADER;
  }
  return GL_VERTEX_SHADER;
}

std::string one_line(std::string log) {
  // The Error is one line: the driver's log lines are joined with " | ".
  std::string out;
  out.reserve(log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    const char c = log[i];
    if (c == '\r') continue;
    if (c == '\n') {
      if (i + 1 < log.size()) out += " | ";
      continue;
    }
    out += c;
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '|')) out.pop_back();
  return out.empty() ? std::string("(the driver gave no log)") : out;
}

// Expands `#include "file"` lines, each file once; `sources` numbers the files for #line.
// `first_line` is the line number of text's first line in its file.
Status expand(std::string_view name, std::string_view text, int number, std::size_t first_line,
              std::vector<std::string>& sources, std::string& out, bool top) {
  std::size_t line_number = first_line - 1;
  while (!text.empty()) {
    const auto end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_number;
    const std::string_view content = trim(line);
    if (!top && content.starts_with("#version")) {
      out += '\n';  // a library's own #version would be a second one; keep line numbers
      continue;
    }
    if (!content.starts_with(kIncludeDirective)) {
      out.append(line);
      out += '\n';
      continue;
    }
    std::string_view target = trim(content.substr(kIncludeDirective.size()));
    if (target.size() < 2 || target.front() != '"' || target.back() != '"') {
      return Error{std::string(name) + ":" + std::to_string(line_number) +
                   ": #include needs a \"file.glsl\""};
    }
    target = target.substr(1, target.size() - 2);
    if (std::find(sources.begin(), sources.end(), target) != sources.end()) {
      out += '\n';  // already included (include guards for free)
      continue;
    }
    const std::optional<std::string_view> included = embedded_shader(target);
    if (!included) {
      return Error{std::string(name) + ":" + std::to_string(line_number) + ": #include \"" +
                   std::string(target) + "\": no such embedded shader"};
    }
    const int included_number = static_cast<int>(sources.size());
    sources.emplace_back(target);
    out += "#line 1 " + std::to_string(included_number) + "\n";
    if (Status status = expand(target, *included, included_number, 1, sources, out, false); !status)
      return status;
    out += "#line " + std::to_string(line_number + 1) + " " + std::to_string(number) + "\n";
  }
  return Ok{};
}

std::string source_legend(const std::vector<std::string>& sources) {
  if (sources.size() < 2) return {};
  std::string legend = " (source numbers:";
  for (std::size_t i = 0; i < sources.size(); ++i) {
    legend += ' ';
    legend += std::to_string(i);
    legend += " = ";
    legend += sources[i];
  }
  return legend + ")";
}

Result<std::string> preprocess_with_legend(std::string_view file_name, std::string_view defines,
                                           std::vector<std::string>& sources) {
  const std::optional<std::string_view> source = embedded_shader(file_name);
  if (!source) return Error{std::string(file_name) + ": no such embedded shader"};
  std::string_view text = *source;
  std::string out;
  out.reserve(text.size() + defines.size() + 64);
  sources.assign(1, std::string(file_name));
  if (!defines.empty()) {
    // Defines go right after the #version line (which must come first in GLSL).
    const std::string_view first = trim(text.substr(0, text.find('\n')));
    if (!first.starts_with("#version")) {
      return Error{std::string(file_name) + ":1: the first line must be #version when defines are given"};
    }
    const auto end = text.find('\n');
    out.append(text.substr(0, end));
    out += '\n';
    out.append(defines);
    if (defines.back() != '\n') out += '\n';
    out += "#line 2 0\n";
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    if (Status status = expand(file_name, text, 0, 2, sources, out, true); !status) return status.error();
    return out;
  }
  if (Status status = expand(file_name, text, 0, 1, sources, out, true); !status) return status.error();
  return out;
}

}  // namespace

std::optional<std::string_view> embedded_shader(std::string_view file_name) {
  const detail::EmbeddedShader* table = detail::embedded_shaders();
  const std::size_t count = detail::embedded_shader_count();
  const detail::EmbeddedShader* end = table + count;
  const auto* it = std::lower_bound(
      table, end, file_name,
      [](const detail::EmbeddedShader& entry, std::string_view name) { return entry.name < name; });
  if (it == end || it->name != file_name) return std::nullopt;
  return it->source;
}

std::vector<std::string_view> embedded_shader_names() {
  std::vector<std::string_view> names;
  const detail::EmbeddedShader* table = detail::embedded_shaders();
  for (std::size_t i = 0; i < detail::embedded_shader_count(); ++i) names.push_back(table[i].name);
  return names;
}

Result<ShaderStage> shader_stage_of(std::string_view file_name) {
  if (ends_with(file_name, ".vert.glsl")) return ShaderStage::vertex;
  if (ends_with(file_name, ".frag.glsl")) return ShaderStage::fragment;
  if (ends_with(file_name, ".geom.glsl")) return ShaderStage::geometry;
  if (ends_with(file_name, ".comp.glsl")) return ShaderStage::compute;
  return Error{std::string(file_name) +
               ": no shader stage in the name (expected .vert.glsl, .frag.glsl, .geom.glsl or .comp.glsl)"};
}

Result<std::string> preprocess_shader(std::string_view file_name, std::string_view defines) {
  std::vector<std::string> sources;
  return preprocess_with_legend(file_name, defines, sources);
}

Result<gl::Shader> compile_shader_source(std::string_view name, ShaderStage stage, std::string_view source) {
  gl::Shader shader = gl::create_shader(gl_stage(stage));
  if (!shader) return Error{std::string(name) + ": glCreateShader failed"};
  const GLchar* text = source.data();
  const auto length = static_cast<GLint>(source.size());
  glShaderSource(shader.id(), 1, &text, &length);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint log_length = 0;
    glGetShaderiv(shader.id(), GL_INFO_LOG_LENGTH, &log_length);
    std::string log(static_cast<std::size_t>(std::max(log_length, 1)), '\0');
    glGetShaderInfoLog(shader.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
    log.resize(std::char_traits<char>::length(log.c_str()));
    return Error{std::string(name) + ": compile error: " + one_line(std::move(log))};
  }
  return shader;
}

Result<gl::Shader> compile_shader(std::string_view file_name, std::string_view defines) {
  Result<ShaderStage> stage = shader_stage_of(file_name);
  if (!stage) return stage.error();
  std::vector<std::string> sources;
  Result<std::string> source = preprocess_with_legend(file_name, defines, sources);
  if (!source) return source.error();
  Result<gl::Shader> shader = compile_shader_source(file_name, *stage, *source);
  if (!shader) return Error{shader.error().message + source_legend(sources)};
  return shader;
}

Result<gl::Program> link_program(std::string_view name, std::span<const gl::Shader> shaders) {
  gl::Program program = gl::create_program();
  if (!program) return Error{std::string(name) + ": glCreateProgram failed"};
  for (const gl::Shader& shader : shaders) glAttachShader(program.id(), shader.id());
  glLinkProgram(program.id());
  for (const gl::Shader& shader : shaders) glDetachShader(program.id(), shader.id());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint log_length = 0;
    glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &log_length);
    std::string log(static_cast<std::size_t>(std::max(log_length, 1)), '\0');
    glGetProgramInfoLog(program.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
    log.resize(std::char_traits<char>::length(log.c_str()));
    return Error{std::string(name) + ": link error: " + one_line(std::move(log))};
  }
  return program;
}

Result<gl::Program> build_program(std::span<const std::string_view> file_names, std::string_view defines) {
  if (file_names.empty()) return Error{"build_program: no shader files given"};
  std::vector<gl::Shader> shaders;
  std::string name;
  for (std::string_view file : file_names) {
    Result<gl::Shader> shader = compile_shader(file, defines);
    if (!shader) return shader.error();
    shaders.push_back(std::move(shader).value());
    name += (name.empty() ? "" : " + ") + std::string(file);
  }
  return link_program(name, shaders);
}

Result<gl::Program> build_program(std::initializer_list<std::string_view> file_names,
                                  std::string_view defines) {
  return build_program(std::span<const std::string_view>(file_names.begin(), file_names.size()), defines);
}

}  // namespace herd::render
