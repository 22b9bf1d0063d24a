// CPU preview rasteriser: project, z-buffer, interpolate normal and UV, shade.
#include "herd/anim/preview.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace herd::anim {

namespace {

glm::vec3 sample(const Image& image, glm::vec2 uv) {
  const int x = std::clamp(static_cast<int>(uv.x * static_cast<float>(image.width)), 0, image.width - 1);
  const int y = std::clamp(static_cast<int>(uv.y * static_cast<float>(image.height)), 0, image.height - 1);
  const std::size_t at = (static_cast<std::size_t>(y) * image.width + x) * image.channels;
  if (image.channels < 3) return glm::vec3(image.pixels[at] / 255.0f);
  return glm::vec3(image.pixels[at], image.pixels[at + 1], image.pixels[at + 2]) / 255.0f;
}

}  // namespace

Image rasterise_preview(const Primitive& mesh, const PreviewView& view, const Image* texture,
                        std::span<const glm::mat4> palette) {
  assert(view.width > 0 && view.height > 0 && "rasterise_preview: empty image");
  assert(mesh.normals.size() == mesh.positions.size() && "rasterise_preview: one normal per vertex");
  const std::size_t n = mesh.positions.size();
  std::vector<glm::vec3> positions(mesh.positions);
  std::vector<glm::vec3> normals(mesh.normals);
  if (!palette.empty()) {
    assert(mesh.joints.size() == n && mesh.weights.size() == n &&
           "rasterise_preview: skinning needs weights");
    for (std::size_t v = 0; v < n; ++v) {
      glm::mat4 m(0.0f);
      for (int k = 0; k < 4; ++k) {
        const std::size_t j = mesh.joints[v][k];
        assert(j < palette.size() && "rasterise_preview: joint outside the palette");
        m += mesh.weights[v][k] * palette[j];
      }
      positions[v] = glm::vec3(m * glm::vec4(mesh.positions[v], 1.0f));
      normals[v] = glm::normalize(glm::mat3(m) * mesh.normals[v]);
    }
  }

  const glm::vec3 forward = glm::normalize(view.direction);
  const glm::vec3 right = glm::normalize(glm::cross(forward, view.up));
  const glm::vec3 up = glm::cross(right, forward);
  glm::vec2 lo(std::numeric_limits<float>::max());
  glm::vec2 hi(std::numeric_limits<float>::lowest());
  std::vector<glm::vec3> screen(n);
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec2 q(glm::dot(positions[v], right), glm::dot(positions[v], up));
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
    screen[v] = {q, glm::dot(positions[v], forward)};
  }
  if (view.ground_line) lo.y = std::min(lo.y, -0.02f);
  const glm::vec2 extent = glm::max(hi - lo, glm::vec2(1e-6f));
  const float scale =
      0.92f * std::min(static_cast<float>(view.width) / extent.x, static_cast<float>(view.height) / extent.y);
  const glm::vec2 centre = 0.5f * (lo + hi);
  auto to_pixel = [&](glm::vec2 q) {
    return glm::vec2(0.5f * static_cast<float>(view.width) + (q.x - centre.x) * scale,
                     0.5f * static_cast<float>(view.height) - (q.y - centre.y) * scale);
  };
  for (glm::vec3& s : screen) s = glm::vec3(to_pixel(glm::vec2(s)), s.z);

  Image image;
  image.name = "preview";
  image.width = view.width;
  image.height = view.height;
  image.channels = 3;
  std::vector<glm::vec3> colour(static_cast<std::size_t>(view.width) * view.height, view.background);
  std::vector<float> depth(colour.size(), std::numeric_limits<float>::max());

  if (view.ground_line && std::abs(up.y) > 0.5f) {
    // The ground plane seen edge-on: a grey band below y = 0.
    const float ground = to_pixel(glm::vec2(0.0f, 0.0f)).y;
    for (int y = std::max(0, static_cast<int>(ground)); y < view.height; ++y)
      for (int x = 0; x < view.width; ++x)
        colour[static_cast<std::size_t>(y) * view.width + x] = glm::vec3(0.62f);
  }

  const glm::vec3 to_light = -glm::normalize(view.light);
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t i0 = mesh.indices[t];
    const std::uint32_t i1 = mesh.indices[t + 1];
    const std::uint32_t i2 = mesh.indices[t + 2];
    const glm::vec3 a = screen[i0];
    const glm::vec3 b = screen[i1];
    const glm::vec3 c = screen[i2];
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(view.width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(view.height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const float px = static_cast<float>(x) + 0.5f;
        const float py = static_cast<float>(y) + 0.5f;
        const float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
        const float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
        const float z = w0 * a.z + w1 * b.z + w2 * c.z;
        const std::size_t at = static_cast<std::size_t>(y) * view.width + x;
        if (z >= depth[at]) continue;
        depth[at] = z;
        glm::vec3 normal = glm::normalize(w0 * normals[i0] + w1 * normals[i1] + w2 * normals[i2]);
        // Inside faces seen through a gap would shade black; light them like the outside.
        if (glm::dot(normal, forward) > 0.0f) normal = -normal;
        glm::vec3 base(0.8f, 0.74f, 0.66f);
        if (texture != nullptr && !mesh.uvs.empty())
          base = sample(*texture, w0 * mesh.uvs[i0] + w1 * mesh.uvs[i1] + w2 * mesh.uvs[i2]);
        const float lambert = std::max(0.0f, glm::dot(normal, to_light));
        colour[at] = base * (0.3f + 0.7f * lambert);
      }
    }
  }

  image.pixels.resize(colour.size() * 3);
  for (std::size_t p = 0; p < colour.size(); ++p)
    for (int k = 0; k < 3; ++k)
      image.pixels[p * 3 + k] =
          static_cast<std::uint8_t>(std::lround(std::clamp(colour[p][k], 0.0f, 1.0f) * 255.0f));
  return image;
}

}  // namespace herd::anim
