#version 450 core
// Quads of a tile list (normalised device coordinates) with the UV-space interface of
// uv_mesh.vert: v_uv is the texel's texture coordinate, v_position is unused (0).
layout(location = 0) in vec2 a_ndc;
out vec2 v_uv;
out vec3 v_position;
#include "vertex_parameters.glsl"
void main() {
  herd_forward_parameters();
  v_uv = a_ndc * 0.5 + 0.5;
  v_position = vec3(0.0);
  gl_Position = vec4(a_ndc, 0.0, 1.0);
}
