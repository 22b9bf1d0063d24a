#version 450 core
// Pass (a): one procedural mask at the fragment's bind-pose position. Several masks of one
// modifier are drawn into the same target with GL_MAX blending: their union.
#include "noise.glsl"
#include "procedural_parameters.glsl"
in vec2 v_uv;
in vec3 v_position;
layout(location = 0) out vec4 o_mask;
void main() {
  HerdProcedural m = herd_procedural_parameters();
  o_mask = vec4(herd_procedural_value(m, v_position), 0.0, 0.0, 1.0);
}
