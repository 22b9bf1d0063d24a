#include "herd/render/mipmap_pass.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <string>
#include <utility>

#include "herd/render/shader.hpp"
#include "pass_gl.hpp"

namespace herd::render {
namespace {

// Three levels per dispatch (an invocation reduces 8 × 8 texels: enough invocations to keep
// every core busy), four in the last one (the small levels cost less than a dispatch).
constexpr int levels_per_dispatch = 3;
constexpr int most_levels = 4;
constexpr int group_size = 8;  // local_size of mipmap_box.comp.glsl

int levels_in(int remaining) { return remaining <= most_levels ? remaining : levels_per_dispatch; }

bool computed(const RenderTarget& target) {
  const int w = target.key.width;
  return target.key.mipmapped && target.key.format == TextureFormat::rgba8 && w > 1 &&
         w == target.key.height && std::has_single_bit(static_cast<unsigned>(w));
}

}  // namespace

Result<MipmapPass> MipmapPass::create() {
  MipmapPass pass;
  for (int n = 1; n <= most_levels; ++n) {
    auto program = build_program({"mipmap_box.comp.glsl"}, "#define HERD_LEVELS " + std::to_string(n) + "\n");
    if (!program) return program.error();
    pass.programs_[static_cast<std::size_t>(n - 1)] = std::move(program).value();
  }
  return pass;
}

int MipmapPass::dispatches(const RenderTarget& target) {
  if (!computed(target)) return 0;
  const int last = std::bit_width(static_cast<unsigned>(target.key.width)) - 1;
  int count = 0;
  for (int level = 0; level < last; level += levels_in(last - level)) ++count;
  return count;
}

void MipmapPass::generate(const RenderTarget& target) const {
  assert(target.key.mipmapped && "MipmapPass::generate: a target without mip levels");
  if (!computed(target)) {
    glGenerateTextureMipmap(target.texture);
    return;
  }
  const int last = std::bit_width(static_cast<unsigned>(target.key.width)) - 1;  // the 1 × 1 level
  // An r32ui view of the same storage: the shader moves whole texels as uints. Made per call (a
  // view holds its storage alive, so a kept one could outlive the target it was made for).
  GLuint view = 0;
  glGenTextures(1, &view);
  glTextureView(view, GL_TEXTURE_2D, target.texture, GL_R32UI, 0, static_cast<GLuint>(last + 1), 0, 1);
  for (int level = 0; level < last;) {
    const int n = levels_in(last - level);
    glUseProgram(programs_[static_cast<std::size_t>(n - 1)].id());
    for (int k = 0; k <= n; ++k) {
      glBindImageTexture(static_cast<GLuint>(k), view, level + k, GL_FALSE, 0,
                         k == 0 ? GL_READ_ONLY : GL_WRITE_ONLY, GL_R32UI);
    }
    const int side = target.key.width >> (level + n);
    const auto groups = static_cast<GLuint>((side + group_size - 1) / group_size);
    glDispatchCompute(groups, groups, 1);
    level += n;
    // The next dispatch loads what this one stored; the last one's levels are sampled, read back
    // or rendered from by whoever comes next.
    glMemoryBarrier(level < last ? GL_SHADER_IMAGE_ACCESS_BARRIER_BIT : GL_ALL_BARRIER_BITS);
  }
  for (GLuint unit = 0; unit <= most_levels; ++unit) {
    glBindImageTexture(unit, 0, 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32UI);
  }
  glUseProgram(0);
  glDeleteTextures(1, &view);
}

}  // namespace herd::render
