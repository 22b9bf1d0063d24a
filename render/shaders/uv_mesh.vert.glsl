#version 450 core
// Draws a mesh in UV space (seed 4.2.1): the vertex lands at 2·uv − 1, so texel (u, v) of the
// target receives the surface point with those texture coordinates; the bind-pose model-space
// position travels to the fragment shader.
layout(location = 0) in vec2 a_uv;
layout(location = 1) in vec3 a_position;
out vec2 v_uv;
out vec3 v_position;
#include "vertex_parameters.glsl"
void main() {
  herd_forward_parameters();
  v_uv = a_uv;
  v_position = a_position;
  gl_Position = vec4(2.0 * a_uv - 1.0, 0.0, 1.0);
}
