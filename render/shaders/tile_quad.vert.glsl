#version 450 core
// Quads of a tile list, given in normalised device coordinates: passes that only need to touch
// some tiles of the target (the dilation's band around the UV charts).
layout(location = 0) in vec2 a_ndc;
#include "vertex_parameters.glsl"
void main() {
  herd_forward_parameters();
  gl_Position = vec4(a_ndc, 0.0, 1.0);
}
