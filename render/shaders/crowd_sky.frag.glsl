#version 450 core
#include "crowd_common.glsl"

in vec2 ndc;

layout(location = 0) uniform mat4 inverse_view_projection;
layout(location = 1) uniform vec3 eye;
layout(location = 2) uniform vec3 zenith;
layout(location = 3) uniform vec3 horizon;

out vec4 colour;

void main() {
  vec4 far_point = inverse_view_projection * vec4(ndc, 1.0, 1.0);
  vec3 direction = normalize(far_point.xyz / far_point.w - eye);
  float up = clamp(direction.y, 0.0, 1.0);
  colour = vec4(linear_to_srgb(mix(horizon, zenith, pow(up, 0.55))), 1.0);
}
