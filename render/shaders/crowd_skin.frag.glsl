#version 450 core
#include "crowd_common.glsl"

in vec3 world_position;
in vec3 world_normal;
in vec2 texture_uv;
flat in uint texture_layer;

layout(binding = 0) uniform sampler2DArray coats;
layout(binding = 1) uniform sampler2D own_texture;  // a primitive's texture that is not the coat

layout(location = 2) uniform vec3 light_direction;  // normalised, toward the light
layout(location = 3) uniform vec3 light_colour;
layout(location = 4) uniform vec3 ambient;
layout(location = 5) uniform vec3 eye;
layout(location = 6) uniform vec4 base_colour;
layout(location = 7) uniform int textured;  // 0: base colour only, 1: the coat, 2: own_texture
layout(location = 8) uniform vec3 horizon;
layout(location = 9) uniform float fade_distance;

out vec4 colour;

void main() {
  vec4 albedo = base_colour;
  if (textured == 1) albedo *= texture(coats, vec3(texture_uv, float(texture_layer)));
  if (textured == 2) albedo *= texture(own_texture, texture_uv);
  vec3 n = normalize(world_normal);
  if (!gl_FrontFacing) n = -n;  // the mesh may be seen from inside at the mouth or ears
  float lambert = max(dot(n, light_direction), 0.0);
  // Hemispherical ambient: undersides get less sky.
  vec3 lit = albedo.rgb * (ambient * (0.7 + 0.3 * n.y) + light_colour * lambert);
  // The crowd fades half as fast as the ground: the horses stay the subject of the frame.
  float fade = distance_fade(distance(world_position, eye), 2.0 * fade_distance);
  colour = vec4(linear_to_srgb(mix(lit, horizon, fade)), 1.0);
}
