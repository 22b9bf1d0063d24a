#version 450 core
// Draws a mesh in UV space (seed 4.2.1): the vertex lands at 2·uv − 1, so texel (u, v) of the
// target receives the surface point with those texture coordinates; the bind-pose model-space
// position travels to the fragment shader.
layout(location = 0) in vec2 a_uv;
layout(location = 1) in vec3 a_position;
out vec2 v_uv;
out vec3 v_position;
#ifdef HERD_FILTER  // the colour filter: its layers' parameters go on as flat inputs
#define HERD_FILTER_VERTEX
#include "filter_parameters.glsl"
#endif
#ifdef HERD_PROCEDURAL  // a procedural pass: its mask's parameters go on as flat inputs
#define HERD_PROCEDURAL_VERTEX
#include "procedural_parameters.glsl"
#endif
void main() {
#ifdef HERD_FILTER
  herd_forward_filter();
#endif
#ifdef HERD_PROCEDURAL
  herd_forward_procedural();
#endif
  v_uv = a_uv;
  v_position = a_position;
  gl_Position = vec4(2.0 * a_uv - 1.0, 0.0, 1.0);
}
