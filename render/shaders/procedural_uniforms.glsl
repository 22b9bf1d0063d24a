// The uniforms of one procedural mask, and the HerdProcedural they make (noise.glsl), shared by
// the mesh-drawn and the position-map procedural passes.
uniform vec3 u_frequency;
uniform vec3 u_displacement;
uniform float u_threshold;
uniform float u_sharpness;
uniform float u_distortion;
uniform vec3 u_bounds_min;
uniform vec3 u_bounds_max;
uniform float u_bounds_falloff;
uniform float u_constant_noise;  // masks of frequency 0 only (HERD_CONSTANT_NOISE)

HerdProcedural herd_procedural_from_uniforms() {
  return HerdProcedural(u_frequency, u_displacement, u_threshold, u_sharpness, u_distortion, u_bounds_min,
                        u_bounds_max, u_bounds_falloff, u_constant_noise);
}
