#version 450 core
// The full-viewport triangle with the UV-space interface of uv_mesh.vert: v_uv is the texel's
// texture coordinate (exact at texel centres), v_position is unused (0).
out vec2 v_uv;
out vec3 v_position;
#ifdef HERD_FILTER  // the colour filter: its layers' parameters go on as flat inputs
#define HERD_FILTER_VERTEX
#include "filter_parameters.glsl"
#endif
void main() {
#ifdef HERD_FILTER
  herd_forward_filter();
#endif
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  v_uv = corner;
  v_position = vec3(0.0);
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
