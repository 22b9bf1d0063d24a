// One procedural mask's parameters (see herd::render::ProceduralTexture), shared by the
// mesh-drawn, full-screen and tiled procedural passes. They are set as uniforms, which the
// vertex stage reads and hands on as flat inputs (HERD_PROCEDURAL_VERTEX): llvmpipe loads a
// uniform with a bounds-checked gather for every block of fragments, while a flat input is set
// up once per triangle and then costs no more than a literal. The values arrive unchanged.
#ifdef HERD_PROCEDURAL_VERTEX
uniform vec3 u_frequency;
uniform vec3 u_displacement;
uniform float u_threshold;
uniform float u_sharpness;
uniform float u_distortion;
uniform vec3 u_bounds_min;
uniform vec3 u_bounds_max;
uniform float u_bounds_falloff;
uniform float u_constant_noise;  // masks of frequency 0 only (HERD_CONSTANT_NOISE)
#define HERD_PROCEDURAL_IO flat out
#else
#define HERD_PROCEDURAL_IO flat in
#endif
HERD_PROCEDURAL_IO vec3 f_frequency;
HERD_PROCEDURAL_IO vec3 f_displacement;
HERD_PROCEDURAL_IO float f_threshold;
HERD_PROCEDURAL_IO float f_sharpness;
HERD_PROCEDURAL_IO float f_distortion;
HERD_PROCEDURAL_IO vec3 f_bounds_min;
HERD_PROCEDURAL_IO vec3 f_bounds_max;
HERD_PROCEDURAL_IO float f_bounds_falloff;
HERD_PROCEDURAL_IO float f_constant_noise;
#undef HERD_PROCEDURAL_IO

#ifdef HERD_PROCEDURAL_VERTEX
void herd_forward_procedural() {
  f_frequency = u_frequency;
  f_displacement = u_displacement;
  f_threshold = u_threshold;
  f_sharpness = u_sharpness;
  f_distortion = u_distortion;
  f_bounds_min = u_bounds_min;
  f_bounds_max = u_bounds_max;
  f_bounds_falloff = u_bounds_falloff;
  f_constant_noise = u_constant_noise;
}
#else
HerdProcedural herd_procedural_parameters() {
  return HerdProcedural(f_frequency, f_displacement, f_threshold, f_sharpness, f_distortion, f_bounds_min,
                        f_bounds_max, f_bounds_falloff, f_constant_noise);
}
#endif
