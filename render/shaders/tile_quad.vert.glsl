#version 450 core
// Quads of a tile list, given in normalised device coordinates: passes that only need to touch
// some tiles of the target (the dilation's band around the UV charts).
layout(location = 0) in vec2 a_ndc;
#ifdef HERD_PROCEDURAL  // a procedural pass: its mask's parameters go on as flat inputs
#define HERD_PROCEDURAL_VERTEX
#include "procedural_parameters.glsl"
#endif
void main() {
#ifdef HERD_PROCEDURAL
  herd_forward_procedural();
#endif
  gl_Position = vec4(a_ndc, 0.0, 1.0);
}
