#include "herd/render/procedural_pass.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "herd/render/noise.hpp"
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
  p.constant_noise = detail::uniform_location(p.program, "u_constant_noise");
  return p;
}

std::string_view ProceduralPass::variant_defines(int variant) {
  return variant == 0 ? "#define HERD_PROCEDURAL\n#define HERD_NO_DISTORTION\n"
         : variant == 1
             ? "#define HERD_PROCEDURAL\n"
             : "#define HERD_PROCEDURAL\n#define HERD_NO_DISTORTION\n#define HERD_CONSTANT_NOISE\n";
}

int ProceduralPass::variant(const ProceduralTexture& t) {
  if (has_constant_noise(t)) return 2;
  return t.distortion != 0.0f ? 1 : 0;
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
  if (program.constant_noise >= 0) glProgramUniform1f(p, program.constant_noise, constant_noise(t));
}

Result<ProceduralPass> ProceduralPass::create() {
  ProceduralPass pass;
  for (int v = 0; v < 3; ++v) {
    const std::string_view defines = variant_defines(v);
    auto tiled = build_program({"tile_quad.vert.glsl", "procedural_map.frag.glsl"}, defines);
    if (!tiled) return tiled.error();
    pass.tiled_[v] = locate(std::move(tiled).value());
    glProgramUniform1i(pass.tiled_[v].program.id(),
                       detail::uniform_location(pass.tiled_[v].program, "u_positions"), 0);
  }
  pass.quad_buffer_ = gl::create_buffer();
  pass.quad_array_ = detail::quad_vertex_array(pass.quad_buffer_);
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

Result<std::size_t> ProceduralPass::render_tiles(std::uint32_t positions, const PositionTiles& tiles,
                                                 std::span<const ProceduralTexture> textures,
                                                 const RenderTarget& target, int channel,
                                                 std::span<const std::uint32_t> restrict_by,
                                                 std::span<const TileRects> within) const {
  assert(tiles.width() == target.key.width && tiles.height() == target.key.height &&
         "ProceduralPass::render_tiles: tiles of another size");
  assert((within.empty() || within.size() == textures.size()) &&
         "ProceduralPass::render_tiles: rectangles for some textures only");
  assert(restrict_by.size() <= static_cast<std::size_t>(max_restricts) &&
         "ProceduralPass::render_tiles: too many image masks");
  // The programs first: a build error leaves the target untouched.
  bool fetch = true;
  for (std::uint32_t texture : restrict_by) fetch = fetch && detail::same_size(texture, target);
  const auto program_of = [&](const ProceduralTexture& t) -> Result<const Program*> {
    const int v = variant(t);
    if (restrict_by.empty()) return &tiled_[v];
    Program& program = restricted_[fetch ? 1 : 0][v][restrict_by.size() - 1];
    if (program.program.id() == 0) {
      const std::string defines = std::string(variant_defines(v)) + "#define HERD_RESTRICTS " +
                                  std::to_string(restrict_by.size()) + "\n" +
                                  (fetch ? "#define HERD_RESTRICT_FETCH\n" : "");
      auto built = build_program({"tile_quad.vert.glsl", "procedural_map.frag.glsl"}, defines);
      if (!built) return built.error();
      program = locate(std::move(built).value());
      const GLuint id = program.program.id();
      glProgramUniform1i(id, detail::uniform_location(program.program, "u_positions"), 0);
      for (int k = 0; k < max_restricts; ++k) {
        const std::string name = "u_restrict[" + std::to_string(k) + "]";
        glProgramUniform1i(id, detail::uniform_location(program.program, name), k + 1);
      }
    }
    return &program;
  };
  std::vector<const Program*> programs;
  for (const ProceduralTexture& t : textures) {
    auto program = program_of(t);
    if (!program) return program.error();
    programs.push_back(*program);
  }
  std::vector<glm::vec2> quads;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  // first vertex, vertex count
  std::size_t shaded = 0;
  for (std::size_t i = 0; i < textures.size(); ++i) {
    const ProceduralTexture& t = textures[i];
    const std::size_t first = quads.size();
    if (!is_zero_everywhere(t)) {
      std::optional<TileRects> found;
      const TileRects& rects =
          within.empty() ? found.emplace(tiles.rects_within(t.bounds_min, t.bounds_max)) : within[i];
      detail::append_quads(quads, rects.rects(), tiles.width(), tiles.height());
      shaded += rects.texels();
    }
    ranges.emplace_back(first, quads.size() - first);
  }
  if (channel < 0) {
    begin_union(target);
  } else {
    detail::bind_target(target);
    glEnable(GL_BLEND);
    glBlendEquation(GL_MAX);
    glBlendFunc(GL_ONE, GL_ONE);
    glColorMask(channel == 0, channel == 1, channel == 2, channel == 3);
  }
  if (!quads.empty()) {
    detail::stream_quads(quad_buffer_, quads);
    glBindTextureUnit(0, positions);
    for (std::size_t k = 0; k < restrict_by.size(); ++k)
      glBindTextureUnit(static_cast<GLuint>(k + 1), restrict_by[k]);
    glBindVertexArray(quad_array_.id());
    for (std::size_t i = 0; i < textures.size(); ++i) {
      if (ranges[i].second == 0) continue;
      const Program& program = *programs[i];
      glUseProgram(program.program.id());
      set(program, textures[i]);
      glDrawArrays(GL_TRIANGLES, static_cast<GLint>(ranges[i].first), static_cast<GLsizei>(ranges[i].second));
    }
    glBindVertexArray(0);
    for (std::size_t k = 0; k <= restrict_by.size(); ++k) glBindTextureUnit(static_cast<GLuint>(k), 0);
  }
  end_union();
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  return shaded;
}

Result<PositionTiles> PositionTiles::create(const FloatImage& positions, int tile) {
  const int w = positions.width;
  const int h = positions.height;
  if (w <= 0 || h <= 0 || positions.channels != 4 ||
      positions.pixels.size() != static_cast<std::size_t>(w) * h * 4) {
    return Error{"position tiles: positions: empty, inconsistent or not 4 channels"};
  }
  if (tile <= 0) return Error{"position tiles: tile: must be positive"};
  PositionTiles tiles;
  tiles.width_ = w;
  tiles.height_ = h;
  tiles.tile_ = tile;
  tiles.tiles_x_ = (w + tile - 1) / tile;
  tiles.tiles_y_ = (h + tile - 1) / tile;
  const std::size_t count = static_cast<std::size_t>(tiles.tiles_x_) * tiles.tiles_y_;
  tiles.lo_.assign(count, glm::vec3(std::numeric_limits<float>::max()));
  tiles.hi_.assign(count, glm::vec3(-std::numeric_limits<float>::max()));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float* texel = &positions.pixels[4 * (static_cast<std::size_t>(y) * w + x)];
      if (!(texel[3] >= 0.5f)) continue;
      const std::size_t t = static_cast<std::size_t>(y / tile) * tiles.tiles_x_ + x / tile;
      const glm::vec3 p{texel[0], texel[1], texel[2]};
      tiles.lo_[t] = glm::min(tiles.lo_[t], p);
      tiles.hi_[t] = glm::max(tiles.hi_[t], p);
    }
  }
  tiles.row_lo_.assign(static_cast<std::size_t>(tiles.tiles_y_),
                       glm::vec3(std::numeric_limits<float>::max()));
  tiles.row_hi_.assign(static_cast<std::size_t>(tiles.tiles_y_),
                       glm::vec3(-std::numeric_limits<float>::max()));
  const std::size_t blocks = static_cast<std::size_t>(tiles.blocks_x()) * tiles.tiles_y_;
  tiles.block_lo_.assign(blocks, glm::vec3(std::numeric_limits<float>::max()));
  tiles.block_hi_.assign(blocks, glm::vec3(-std::numeric_limits<float>::max()));
  for (std::size_t t = 0; t < count; ++t) {
    const std::size_t row = t / static_cast<std::size_t>(tiles.tiles_x_);
    const std::size_t block = row * tiles.blocks_x() + (t % tiles.tiles_x_) / block_tiles;
    tiles.row_lo_[row] = glm::min(tiles.row_lo_[row], tiles.lo_[t]);
    tiles.row_hi_[row] = glm::max(tiles.row_hi_[row], tiles.hi_[t]);
    tiles.block_lo_[block] = glm::min(tiles.block_lo_[block], tiles.lo_[t]);
    tiles.block_hi_[block] = glm::max(tiles.block_hi_[block], tiles.hi_[t]);
  }
  return tiles;
}

std::size_t PositionTiles::covered_tiles() const {
  std::size_t n = 0;
  for (std::size_t t = 0; t < lo_.size(); ++t) n += lo_[t].x <= hi_[t].x ? 1 : 0;
  return n;
}

namespace {

// Closed boxes: a tile touching the bounds' face is kept (the mask is 0 there, but cheap).
bool boxes_meet(glm::vec3 lo, glm::vec3 hi, glm::vec3 bounds_lo, glm::vec3 bounds_hi) {
  return glm::all(glm::lessThanEqual(lo, bounds_hi)) && glm::all(glm::greaterThanEqual(hi, bounds_lo));
}

}  // namespace

TileRects PositionTiles::rects_within(glm::vec3 lo, glm::vec3 hi) const {
  // A row, or a block of a row, whose tiles' box misses the bounds has no tile that meets them:
  // most tiles are never tested on their own (each coat asks this for every mask).
  bool row_meets = false;
  bool block_meets = false;
  return rects_where(width_, height_, tile_, [&](int tx, int ty) {
    const auto row = static_cast<std::size_t>(ty);
    if (tx == 0) row_meets = boxes_meet(row_lo_[row], row_hi_[row], lo, hi);
    if (!row_meets) return false;
    if (tx % block_tiles == 0) {
      const std::size_t block = row * blocks_x() + static_cast<std::size_t>(tx / block_tiles);
      block_meets = boxes_meet(block_lo_[block], block_hi_[block], lo, hi);
    }
    const std::size_t t = row * static_cast<std::size_t>(tiles_x_) + static_cast<std::size_t>(tx);
    return block_meets && boxes_meet(lo_[t], hi_[t], lo, hi);
  });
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

void NoiseProbe::render(const RenderTarget& target, glm::vec3 origin, glm::vec3 step_x,
                        glm::vec3 step_y) const {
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
