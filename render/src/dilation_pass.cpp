#include "herd/render/dilation_pass.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "herd/render/shader.hpp"
#include "pass_gl.hpp"

namespace herd::render {

anim::Image dilate_reference(const anim::Image& rgba, int iterations) {
  assert(rgba.channels == 4 && "dilate_reference: RGBA images only");
  anim::Image current = rgba;
  anim::Image next = rgba;
  const int w = rgba.width;
  const int h = rgba.height;
  for (int it = 0; it < iterations; ++it) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t at = 4 * (static_cast<std::size_t>(y) * w + x);
        if (current.pixels[at + 3] >= 128) continue;  // covered: alpha ≥ 0.5
        float sum[3] = {0.0f, 0.0f, 0.0f};
        int count = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx;
            const int qy = y + dy;
            if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const std::size_t q = 4 * (static_cast<std::size_t>(qy) * w + qx);
            if (current.pixels[q + 3] < 128) continue;
            for (int c = 0; c < 3; ++c) sum[c] += static_cast<float>(current.pixels[q + c]) / 255.0f;
            ++count;
          }
        }
        if (count == 0) continue;
        for (int c = 0; c < 3; ++c) {
          next.pixels[at + c] =
              static_cast<std::uint8_t>(std::lround(sum[c] / static_cast<float>(count) * 255.0f));
        }
        next.pixels[at + 3] = 255;
      }
    }
    current.pixels = next.pixels;
  }
  return current;
}

Result<DilationMap> DilationMap::compute(const anim::Image& coverage, int margin) {
  const int w = coverage.width;
  const int h = coverage.height;
  const int c = coverage.channels;
  if (w <= 0 || h <= 0 || c <= 0 || coverage.pixels.size() != static_cast<std::size_t>(w) * h * c) {
    return Error{"dilation map: coverage: empty or inconsistent image"};
  }
  if (w >= DilationMap::beyond || h >= DilationMap::beyond) return Error{"dilation map: coverage: too large"};
  if (margin < 0) return Error{"dilation map: margin: must not be negative"};
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x; };
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < covered.size(); ++i)
    covered[i] = coverage.pixels[i * c + (c - 1)] >= 128 ? 1 : 0;
  // Chebyshev distance to the charts, capped at margin + 1: rows (two sweeps), then columns.
  const int far = margin + 1;
  std::vector<int> row(covered.size(), far);
  for (int y = 0; y < h; ++y) {
    int d = far;
    for (int x = 0; x < w; ++x) row[at(x, y)] = d = covered[at(x, y)] ? 0 : std::min(far, d + 1);
    d = far;
    for (int x = w - 1; x >= 0; --x) {
      d = covered[at(x, y)] ? 0 : std::min(far, d + 1);
      row[at(x, y)] = std::min(row[at(x, y)], d);
    }
  }
  DilationMap map;
  map.width_ = w;
  map.height_ = h;
  map.margin_ = margin;
  map.texels_.assign(2 * covered.size(), DilationMap::beyond);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = at(x, y);
      if (covered[i]) {
        map.texels_[2 * i] = static_cast<std::uint16_t>(x);
        map.texels_[2 * i + 1] = static_cast<std::uint16_t>(y);
        continue;
      }
      int chebyshev = far;
      for (int dy = -margin; dy <= margin && chebyshev > 1; ++dy) {
        const int qy = y + dy;
        if (qy >= 0 && qy < h) chebyshev = std::min(chebyshev, std::max(std::abs(dy), row[at(x, qy)]));
      }
      if (chebyshev > margin) continue;
      // The nearest covered texel: rings outward until no closer one can follow.
      long best = -1;
      int best_d2 = 1 << 30;
      for (int r = chebyshev; r <= margin && r * r <= best_d2; ++r) {
        const auto consider = [&](int qx, int qy) {
          if (qx < 0 || qy < 0 || qx >= w || qy >= h || !covered[at(qx, qy)]) return;
          const int d2 = (qx - x) * (qx - x) + (qy - y) * (qy - y);
          const long q = static_cast<long>(at(qx, qy));
          if (d2 < best_d2 || (d2 == best_d2 && q < best)) {
            best_d2 = d2;
            best = q;
          }
        };
        for (int qx = x - r; qx <= x + r; ++qx) {
          consider(qx, y - r);
          consider(qx, y + r);
        }
        for (int qy = y - r + 1; qy <= y + r - 1; ++qy) {
          consider(x - r, qy);
          consider(x + r, qy);
        }
      }
      if (best < 0) continue;  // unreachable: the band holds a covered texel within the margin
      map.texels_[2 * i] = static_cast<std::uint16_t>(best % w);
      map.texels_[2 * i + 1] = static_cast<std::uint16_t>(best / w);
      ++map.filled_;
    }
  }
  map.classify_tiles();
  return map;
}

void DilationMap::classify_tiles() {
  constexpr int tile = tile_size;
  const int w = width_;
  const int h = height_;
  const int tiles_x = (w + tile - 1) / tile;
  const int tiles_y = (h + tile - 1) / tile;
  // Per tile: covered and filled texels, then its kind (-1: not live).
  std::vector<int> covered(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  std::vector<int> filled(covered.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (texels_[2 * i] == beyond) continue;
      const bool self = texels_[2 * i] == x && texels_[2 * i + 1] == y;
      ++(self ? covered : filled)[static_cast<std::size_t>(y / tile) * tiles_x + x / tile];
    }
  }
  std::vector<int> kind(covered.size(), -1);
  for (int ty = 0; ty < tiles_y; ++ty) {
    for (int tx = 0; tx < tiles_x; ++tx) {
      const std::size_t t = static_cast<std::size_t>(ty) * tiles_x + tx;
      const int area =
          (std::min(w, (tx + 1) * tile) - tx * tile) * (std::min(h, (ty + 1) * tile) - ty * tile);
      if (covered[t] == area) {
        kind[t] = static_cast<int>(TileKind::interior);
      } else if (covered[t] > 0) {
        kind[t] = static_cast<int>(TileKind::edge);
      } else if (filled[t] > 0) {
        kind[t] = static_cast<int>(TileKind::margin);
      }
    }
  }
  tile_kinds_.assign(kind.begin(), kind.end());
  TileRects rects[3] = {{w, h, tile}, {w, h, tile}, {w, h, tile}};
  for_each_run(
      tiles_x, tiles_y,
      [&](int tx, int ty) {
        const int k = kind[static_cast<std::size_t>(ty) * tiles_x + tx];
        return k >= 0 ? std::optional<int>(k) : std::nullopt;
      },
      [&](int ty, int tx0, int tx1, int k) {
        rects[k].add_run(ty, tx0, tx1);
        kind_tiles_[k] += static_cast<std::size_t>(tx1 - tx0);
      });
  for (int k = 0; k < 3; ++k) kind_rects_[k] = rects[k].rects();
  live_tiles_ = kind_tiles_[0] + kind_tiles_[1] + kind_tiles_[2];
}

Result<DilationMap> DilationMap::create(const anim::Image& coverage, int margin) {
  auto map = compute(coverage, margin);
  if (!map) return map;
  map->upload();
  return map;
}

void DilationMap::upload() {
  texture_ = gl::create_texture(GL_TEXTURE_2D);
  const GLuint t = texture_.id();
  glTextureStorage2D(t, 1, GL_RG16UI, width_, height_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(t, 0, 0, 0, width_, height_, GL_RG_INTEGER, GL_UNSIGNED_SHORT, texels_.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  std::vector<glm::vec2> vertices;
  for (int k = 0; k < 3; ++k) {
    kind_first_[k] = vertices.size() / 6;
    detail::append_quads(vertices, kind_rects_[k], width_, height_);
  }
  tile_vertices_ = gl::create_buffer();
  if (!vertices.empty()) {
    glNamedBufferStorage(tile_vertices_.id(), static_cast<GLsizeiptr>(vertices.size() * sizeof(glm::vec2)),
                         vertices.data(), 0);
  }
  tile_array_ = detail::quad_vertex_array(tile_vertices_);
}

void DilationMap::draw_live_tiles(TileKind kind, std::size_t slice, std::size_t slices) const {
  assert(slices > 0 && slice < slices && "DilationMap::draw_live_tiles: no such slice");
  // Shares of about equal texels: slice s draws the rectangles that start in its share.
  const auto k = static_cast<std::size_t>(kind);
  const std::vector<TexelRect>& rects = kind_rects_[k];
  std::size_t total = 0;
  for (const TexelRect& r : rects) total += r.texels();
  std::size_t begin = 0, end = 0, before = 0;
  for (std::size_t i = 0; i < rects.size(); ++i) {
    if (before * slices < total * slice) begin = i + 1;
    if (before * slices < total * (slice + 1)) end = i + 1;
    before += rects[i].texels();
  }
  if (begin == end) return;
  glBindVertexArray(tile_array_.id());
  glDrawArrays(GL_TRIANGLES, static_cast<GLint>((kind_first_[k] + begin) * 6),
               static_cast<GLsizei>((end - begin) * 6));
  glBindVertexArray(0);
}

long DilationMap::source(int x, int y) const {
  assert(x >= 0 && y >= 0 && x < width_ && y < height_ && "DilationMap::source: outside the map");
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + x;
  if (texels_[2 * i] == beyond) return -1;
  return static_cast<long>(texels_[2 * i + 1]) * width_ + texels_[2 * i];
}

anim::Image DilationMap::apply(const anim::Image& rgba) const {
  assert(rgba.channels == 4 && rgba.width == width_ && rgba.height == height_ &&
         "DilationMap::apply: RGBA of the map's size");
  anim::Image out = rgba;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const long q = source(x, y);
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + x;
      if (q < 0 || static_cast<std::size_t>(q) == i) continue;
      for (int c = 0; c < 3; ++c) out.pixels[4 * i + c] = rgba.pixels[4 * static_cast<std::size_t>(q) + c];
      out.pixels[4 * i + 3] = 255;
    }
  }
  return out;
}

Result<DilationPass> DilationPass::create() {
  auto program = build_program({"pass_quad.vert.glsl", "dilation.frag.glsl"});
  if (!program) return program.error();
  DilationPass pass;
  pass.program_ = std::move(program).value();
  glProgramUniform1i(pass.program_.id(), detail::uniform_location(pass.program_, "u_source"), 0);
  pass.empty_ = gl::create_vertex_array();
  return pass;
}

int DilationPass::run(const RenderTarget& source, const RenderTarget& spare, int iterations) const {
  assert(source.key.width == spare.key.width && source.key.height == spare.key.height &&
         source.key.format == spare.key.format && "DilationPass::run: targets differ");
  if (iterations <= 0) return 0;
  const RenderTarget* from = &source;
  const RenderTarget* to = &spare;
  glUseProgram(program_.id());
  glBindVertexArray(empty_.id());
  for (int i = 0; i < iterations; ++i) {
    detail::bind_target(*to);
    glBindTextureUnit(0, from->texture);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::swap(from, to);
  }
  glBindTextureUnit(0, 0);
  glBindVertexArray(0);
  glUseProgram(0);
  return from == &source ? 0 : 1;
}

}  // namespace herd::render
