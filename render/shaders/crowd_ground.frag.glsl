#version 450 core
#include "crowd_common.glsl"

in vec3 world_position;

layout(location = 3) uniform vec3 light_direction;
layout(location = 4) uniform vec3 light_colour;
layout(location = 5) uniform vec3 ambient;
layout(location = 6) uniform vec3 eye;
layout(location = 7) uniform vec3 grass;
layout(location = 8) uniform vec3 horizon;
layout(location = 9) uniform float fade_distance;

out vec4 colour;

float hash(vec2 cell) { return fract(sin(dot(cell, vec2(127.1, 311.7))) * 43758.5453); }

// Value noise: smooth, cheap, deterministic.
float value_noise(vec2 p) {
  vec2 cell = floor(p);
  vec2 f = fract(p);
  f = f * f * (3.0 - 2.0 * f);
  float a = hash(cell), b = hash(cell + vec2(1, 0)), c = hash(cell + vec2(0, 1)), d = hash(cell + vec2(1, 1));
  return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

void main() {
  vec2 p = world_position.xz;
  float patches = 0.55 * value_noise(p * 0.35) + 0.3 * value_noise(p * 1.7) + 0.15 * value_noise(p * 7.0);
  vec3 albedo = grass * mix(0.7, 1.3, patches) + vec3(0.05, 0.03, 0.0) * value_noise(p * 0.11);
  float lambert = max(light_direction.y, 0.0);
  vec3 lit = albedo * (ambient + light_colour * lambert);
  float fade = distance_fade(distance(world_position, eye), fade_distance);
  colour = vec4(linear_to_srgb(mix(lit, horizon, fade)), 1.0);
}
