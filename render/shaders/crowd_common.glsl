// Shared by the crowd renderer's shaders: sRGB encoding (the targets are plain 8-bit, so the
// shaders encode) and the distance fade of the ground and the crowd into the horizon colour.

vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  vec3 low = c * 12.92;
  vec3 high = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
  return mix(low, high, step(vec3(0.0031308), c));
}

// 0 near the eye, 1 at fade_distance and beyond; smooth so the horizon has no visible edge.
float distance_fade(float distance, float fade_distance) {
  float t = clamp(distance / fade_distance, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
