#version 450 core
// One triangle covering the whole viewport; fragment shaders work from gl_FragCoord.
#ifdef HERD_PROCEDURAL  // a procedural pass: its mask's parameters go on as flat inputs
#define HERD_PROCEDURAL_VERTEX
#include "procedural_parameters.glsl"
#endif
void main() {
#ifdef HERD_PROCEDURAL
  herd_forward_procedural();
#endif
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
