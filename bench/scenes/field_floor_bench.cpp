// The software rasteriser's own cost for the field view's geometry (issue 17 §5): BM_FieldFloor/N
// draws N horses of the field view at its camera, 1280×720, as one instanced draw of the built-in
// horse's coarsest level (what BM_FieldFrame draws for nearly all of them), with the least a
// renderer can do: the vertex shader places each bind-pose vertex by the horse's root (one matrix
// a horse, no skinning), the fragment shader a constant colour with one light. No stage, no
// coats, no culling (every horse is drawn). Each iteration is the draw and glFinish, so the
// median is what the driver needs for those triangles alone: a frame-time target below it cannot
// be met by any shader work on that driver. BM_FieldFloorSkinned/N is the same draw with the
// crowd renderer's four-joint skinning from the posed palettes, for the skinning's share.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "herd/anim/horse.hpp"
#include "herd/anim/levels.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/render/context.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/log.hpp"
#include "herd/render/shader.hpp"
#include "herd/systems/simulation.hpp"
#include "frame_stats.hpp"
#include "stage.hpp"

namespace {

using namespace herd;
namespace gl = herd::render::gl;

constexpr int frame_width = 1280;
constexpr int frame_height = 720;

// After the #version line and, skinned, "#define SKINNED".
constexpr const char* vertex_body = R"(
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 3) in uvec4 joints;
layout(location = 4) in vec4 weights;
layout(std430, binding = 0) readonly buffer Palettes { mat4 palettes[]; };
layout(location = 0) uniform mat4 view_projection;
layout(location = 1) uniform int joint_count;
out vec3 world_normal;
void main() {
  int base = gl_InstanceID * joint_count;
#ifdef SKINNED
  mat4 world = weights.x * palettes[base + int(joints.x)] + weights.y * palettes[base + int(joints.y)] +
               weights.z * palettes[base + int(joints.z)] + weights.w * palettes[base + int(joints.w)];
#else
  mat4 world = palettes[base];  // the root's: the horse in its bind pose where it stands
#endif
  world_normal = mat3(world) * normal;
  gl_Position = view_projection * world * vec4(position, 1.0);
}
)";

constexpr const char* fragment_source = R"(#version 450 core
in vec3 world_normal;
out vec4 colour;
void main() {
  vec3 n = normalize(world_normal);
  colour = vec4(vec3(0.6, 0.4, 0.25) * (0.35 + max(dot(n, normalize(vec3(0.45, 0.8, 0.35))), 0.0)), 1.0);
}
)";

// One field of N horses and what it takes to draw their coarsest level.
struct Floor {
  std::unique_ptr<render::Context> context;
  std::optional<render::OffscreenTarget> target;
  gl::Program program;
  gl::VertexArray vao;
  std::vector<gl::Buffer> buffers;
  gl::Buffer palettes;
  GLsizei index_count = 0;
  int joints = 0;
  int horses = 0;
  render::Camera camera;
};

template <class T>
gl::Buffer upload(const std::vector<T>& data) {
  gl::Buffer buffer = gl::create_buffer();
  glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), 0);
  return buffer;
}

std::unique_ptr<Floor> make_floor(int horses, bool skinned, std::string& error) {
  static render::StderrLogger logger(render::LogLevel::warning);
  auto floor = std::make_unique<Floor>();
  auto context = render::create_headless_context(logger);
  if (!context) {
    error = context.error().message;
    return nullptr;
  }
  floor->context = std::move(context).value();
  auto target = render::OffscreenTarget::create(frame_width, frame_height);
  if (!target) {
    error = target.error().message;
    return nullptr;
  }
  floor->target.emplace(std::move(target).value());
  const std::string vertex = std::string("#version 450 core\n") + (skinned ? "#define SKINNED\n" : "") + vertex_body;
  auto vs = render::compile_shader_source("floor.vert", render::ShaderStage::vertex, vertex);
  auto fs = render::compile_shader_source("floor.frag", render::ShaderStage::fragment, fragment_source);
  if (!vs || !fs) {
    error = !vs ? vs.error().message : fs.error().message;
    return nullptr;
  }
  std::vector<gl::Shader> shaders;
  shaders.push_back(std::move(vs).value());
  shaders.push_back(std::move(fs).value());
  auto program = render::link_program("floor", shaders);
  if (!program) {
    error = program.error().message;
    return nullptr;
  }
  floor->program = std::move(program).value();

  anim::Model model = anim::build_horse(16);
  anim::build_levels(model);
  const anim::Primitive& primitive = model.meshes.at(0).primitives.at(0);
  const std::vector<std::uint32_t>& coarsest = anim::level_indices(primitive, primitive.levels.size());
  floor->index_count = static_cast<GLsizei>(coarsest.size());
  floor->vao = gl::create_vertex_array();
  const GLuint vao = floor->vao.id();
  floor->buffers.push_back(upload(primitive.positions));
  floor->buffers.push_back(upload(primitive.normals));
  floor->buffers.push_back(upload(primitive.joints));
  floor->buffers.push_back(upload(primitive.weights));
  floor->buffers.push_back(upload(coarsest));
  const auto attribute = [&](GLuint location, std::size_t buffer, GLint size, GLenum type, GLsizei stride) {
    glVertexArrayVertexBuffer(vao, location, floor->buffers[buffer].id(), 0, stride);
    if (type == GL_FLOAT) {
      glVertexArrayAttribFormat(vao, location, size, type, GL_FALSE, 0);
    } else {
      glVertexArrayAttribIFormat(vao, location, size, type, 0);
    }
    glVertexArrayAttribBinding(vao, location, location);
    glEnableVertexArrayAttrib(vao, location);
  };
  attribute(0, 0, 3, GL_FLOAT, sizeof(glm::vec3));
  attribute(1, 1, 3, GL_FLOAT, sizeof(glm::vec3));
  attribute(3, 2, 4, GL_UNSIGNED_SHORT, sizeof(primitive.joints[0]));
  attribute(4, 3, 4, GL_FLOAT, sizeof(glm::vec4));
  glVertexArrayElementBuffer(vao, floor->buffers[4].id());

  // The field's herd posed as the parade poses it.
  const systems::SceneConfig scene = scenes::field_scene_for(horses, 20261212);
  auto simulation = systems::Simulation::create_builtin(scene);
  if (!simulation) {
    error = simulation.error().message;
    return nullptr;
  }
  ecs::Registry registry;
  simulation->spawn(registry, static_cast<std::size_t>(horses));
  if (auto stepped = simulation->step(registry, 0.0f); !stepped) {
    error = stepped.error().message;
    return nullptr;
  }
  const std::span<const glm::mat4> posed = simulation->palettes();
  floor->palettes = upload(std::vector<glm::mat4>(posed.begin(), posed.end()));
  floor->joints = static_cast<int>(posed.size() / static_cast<std::size_t>(horses));
  floor->horses = horses;
  floor->camera = scenes::field_camera_for(scene, frame_width, frame_height);
  return floor;
}

void run_floor(benchmark::State& state, bool skinned) {
  const int horses = static_cast<int>(state.range(0));
  std::string error;
  const std::unique_ptr<Floor> floor = make_floor(horses, skinned, error);
  if (!floor) {
    state.SkipWithError(error.c_str());
    return;
  }
  scenes::FrameTimeHistogram frames;
  const glm::mat4 view_projection = floor->camera.projection * floor->camera.view;
  const auto draw = [&] {
    const render::FrameTarget target = floor->target->frame_target();
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
    glViewport(0, 0, target.width, target.height);
    glClearColor(0.5f, 0.6f, 0.7f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);  // both faces drawn, as the crowd renderer draws them
    glUseProgram(floor->program.id());
    glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform1i(1, floor->joints);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, floor->palettes.id());
    glBindVertexArray(floor->vao.id());
    glDrawElementsInstanced(GL_TRIANGLES, floor->index_count, GL_UNSIGNED_INT, nullptr, floor->horses);
    glFinish();
  };
  draw();  // the first draw compiles the driver's shader variants
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    draw();
    frames.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  state.counters["median_ms"] = frames.quantile(0.5);
  state.counters["p99_ms"] = frames.quantile(0.99);
  state.counters["horses"] = horses;
  state.counters["triangles"] = static_cast<double>(floor->index_count / 3) * horses;
}

void BM_FieldFloor(benchmark::State& state) { run_floor(state, false); }
void BM_FieldFloorSkinned(benchmark::State& state) { run_floor(state, true); }
// BM_FieldFrame's crowds but 3,000: 300, 1,000 and 10,000 horses.
void field_crowds(benchmark::internal::Benchmark* benchmark) {
  benchmark->Arg(300)->Arg(1000)->Arg(10000)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_FieldFloor)->Apply(field_crowds);
BENCHMARK(BM_FieldFloorSkinned)->Apply(field_crowds);

}  // namespace
