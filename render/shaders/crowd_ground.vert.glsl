#version 450 core
// The ground: a square on y = 0 centred under `centre`, two triangles from gl_VertexID.

layout(location = 0) uniform mat4 view_projection;
layout(location = 1) uniform vec2 centre;
layout(location = 2) uniform float half_size;

out vec3 world_position;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  vec2 xz = centre + corners[gl_VertexID] * half_size;
  world_position = vec3(xz.x, 0.0, xz.y);
  gl_Position = view_projection * vec4(world_position, 1.0);
}
