#version 450 core
// One triangle covering the whole viewport; fragment shaders work from gl_FragCoord.
#include "vertex_parameters.glsl"
void main() {
  herd_forward_parameters();
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
