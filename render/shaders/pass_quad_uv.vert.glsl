#version 450 core
// The full-viewport triangle with the UV-space interface of uv_mesh.vert: v_uv is the texel's
// texture coordinate (exact at texel centres), v_position is unused (0).
out vec2 v_uv;
out vec3 v_position;
#include "vertex_parameters.glsl"
void main() {
  herd_forward_parameters();
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  v_uv = corner;
  v_position = vec3(0.0);
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
