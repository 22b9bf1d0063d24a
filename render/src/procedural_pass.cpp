#include "herd/render/procedural_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

#include "herd/render/shader.hpp"
#include "pass_gl.hpp"

namespace herd::render {

ProceduralPass::Program ProceduralPass::locate(gl::Program program) {
  Program p;
  p.program = std::move(program);
  p.frequency = detail::uniform_location(p.program, "u_frequency");
  p.displacement = detail::uniform_location(p.program, "u_displacement");
  p.threshold = detail::uniform_location(p.program, "u_threshold");
  p.sharpness = detail::uniform_location(p.program, "u_sharpness");
  p.distortion = detail::uniform_location(p.program, "u_distortion");
  p.bounds_min = detail::uniform_location(p.program, "u_bounds_min");
  p.bounds_max = detail::uniform_location(p.program, "u_bounds_max");
  p.bounds_falloff = detail::uniform_location(p.program, "u_bounds_falloff");
  return p;
}

void ProceduralPass::set(const Program& program, const ProceduralTexture& t) {
  const GLuint p = program.program.id();
  glProgramUniform3fv(p, program.frequency, 1, &t.frequency.x);
  glProgramUniform3fv(p, program.displacement, 1, &t.displacement.x);
  glProgramUniform1f(p, program.threshold, t.threshold);
  glProgramUniform1f(p, program.sharpness, t.sharpness);
  glProgramUniform1f(p, program.distortion, t.distortion);
  glProgramUniform3fv(p, program.bounds_min, 1, &t.bounds_min.x);
  glProgramUniform3fv(p, program.bounds_max, 1, &t.bounds_max.x);
  glProgramUniform1f(p, program.bounds_falloff, t.bounds_falloff);
}

Result<ProceduralPass> ProceduralPass::create() {
  ProceduralPass pass;
  for (int distorted = 0; distorted < 2; ++distorted) {
    const std::string_view defines = distorted != 0 ? "" : "#define HERD_NO_DISTORTION\n";
    auto mesh = build_program({"uv_mesh.vert.glsl", "procedural.frag.glsl"}, defines);
    if (!mesh) return mesh.error();
    auto mapped = build_program({"pass_quad.vert.glsl", "procedural_map.frag.glsl"}, defines);
    if (!mapped) return mapped.error();
    pass.mesh_[distorted] = locate(std::move(mesh).value());
    pass.mapped_[distorted] = locate(std::move(mapped).value());
    const gl::Program& m = pass.mapped_[distorted].program;
    glProgramUniform1i(m.id(), detail::uniform_location(m, "u_positions"), 0);
  }
  pass.empty_ = gl::create_vertex_array();
  return pass;
}

namespace {

// GL_MAX blending: each mask drawn adds itself to the union.
void begin_union(const RenderTarget& target) {
  detail::bind_target(target);
  detail::clear_bound_target();
  glEnable(GL_BLEND);
  glBlendEquation(GL_MAX);
  glBlendFunc(GL_ONE, GL_ONE);
}

void end_union() {
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glBlendEquation(GL_FUNC_ADD);
  glUseProgram(0);
}

}  // namespace

std::size_t ProceduralPass::render(const UvMesh& mesh, std::span<const ProceduralTexture> textures,
                                   const RenderTarget& target, bool restrict_to_bounds) const {
  begin_union(target);
  std::size_t drawn = 0;
  for (const ProceduralTexture& t : textures) {
    const Program& program = mesh_[t.distortion != 0.0f ? 1 : 0];
    glUseProgram(program.program.id());
    set(program, t);
    if (restrict_to_bounds) {
      drawn += mesh.draw_within(t.bounds_min, t.bounds_max);
    } else {
      mesh.draw();
      drawn += mesh.triangle_count();
    }
  }
  end_union();
  return drawn;
}

std::size_t ProceduralPass::render_mapped(const UvMesh& mesh, std::uint32_t positions,
                                          std::span<const ProceduralTexture> textures, const RenderTarget& target,
                                          bool restrict_to_bounds) const {
  begin_union(target);
  glBindTextureUnit(0, positions);
  glBindVertexArray(empty_.id());
  const int w = target.key.width;
  const int h = target.key.height;
  std::size_t shaded = 0;
  for (const ProceduralTexture& t : textures) {
    if (restrict_to_bounds) {
      const UvMesh::UvRect rect = mesh.uv_rect_within(t.bounds_min, t.bounds_max);
      if (rect.empty()) continue;
      // Whole texels around the rectangle, one more each side for the rasteriser's rounding.
      const int x0 = std::clamp(static_cast<int>(std::floor(rect.min.x * static_cast<float>(w))) - 1, 0, w);
      const int y0 = std::clamp(static_cast<int>(std::floor(rect.min.y * static_cast<float>(h))) - 1, 0, h);
      const int x1 = std::clamp(static_cast<int>(std::ceil(rect.max.x * static_cast<float>(w))) + 1, 0, w);
      const int y1 = std::clamp(static_cast<int>(std::ceil(rect.max.y * static_cast<float>(h))) + 1, 0, h);
      if (x1 <= x0 || y1 <= y0) continue;
      glEnable(GL_SCISSOR_TEST);
      glScissor(x0, y0, x1 - x0, y1 - y0);
      shaded += static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0);
    } else {
      glDisable(GL_SCISSOR_TEST);
      shaded += static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    }
    const Program& program = mapped_[t.distortion != 0.0f ? 1 : 0];
    glUseProgram(program.program.id());
    set(program, t);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glBindVertexArray(0);
  glBindTextureUnit(0, 0);
  end_union();
  return shaded;
}

Result<PositionMapPass> PositionMapPass::create() {
  auto program = build_program({"uv_mesh.vert.glsl", "position_map.frag.glsl"});
  if (!program) return program.error();
  PositionMapPass pass;
  pass.program_ = std::move(program).value();
  return pass;
}

void PositionMapPass::render(const UvMesh& mesh, const RenderTarget& target) const {
  detail::bind_target(target);
  detail::clear_bound_target();
  glUseProgram(program_.id());
  mesh.draw();
  glUseProgram(0);
}

Result<NoiseProbe> NoiseProbe::create() {
  auto program = build_program({"pass_quad.vert.glsl", "noise_probe.frag.glsl"});
  if (!program) return program.error();
  NoiseProbe probe;
  probe.program_ = std::move(program).value();
  probe.empty_ = gl::create_vertex_array();
  probe.origin_ = detail::uniform_location(probe.program_, "u_origin");
  probe.step_x_ = detail::uniform_location(probe.program_, "u_step_x");
  probe.step_y_ = detail::uniform_location(probe.program_, "u_step_y");
  return probe;
}

void NoiseProbe::render(const RenderTarget& target, glm::vec3 origin, glm::vec3 step_x, glm::vec3 step_y) const {
  detail::bind_target(target);
  const GLuint p = program_.id();
  glProgramUniform3fv(p, origin_, 1, &origin.x);
  glProgramUniform3fv(p, step_x_, 1, &step_x.x);
  glProgramUniform3fv(p, step_y_, 1, &step_y.x);
  glUseProgram(p);
  glBindVertexArray(empty_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace herd::render
