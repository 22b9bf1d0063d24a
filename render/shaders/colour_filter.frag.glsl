#version 450 core
// Pass (d): colour filters (seed ch. 2) applied in order, each through its mask:
//   brightness = 0.25·lightness, contrast = 0.40·lightness + 1,
//   c' = (c − 0.5)·contrast + 0.5 + brightness, then S += saturation in HSV,
//   out = mix(c, filtered, mask).
// Alpha is the chart coverage the dilation pass reads: drawn over the mesh in UV space it is 1
// where the mesh lands (the target is cleared to 0 first); drawn full-screen it comes from the
// position map's alpha.
#define HERD_FILTER_LAYERS 8  // ColourFilterPass::max_layers; main() unrolls this many
#ifndef HERD_MASK_UNITS
#define HERD_MASK_UNITS 8
#endif
in vec2 v_uv;
in vec3 v_position;
uniform sampler2D u_source;                 // unit 0
uniform sampler2D u_coverage;               // unit 1 (full-screen without dilation)
uniform usampler2D u_dilation;              // unit 1 (with HERD_DILATE): DilationMap, rg16ui
uniform sampler2D u_masks[HERD_MASK_UNITS];  // units 2, 3, ...
uniform float u_lightness[HERD_FILTER_LAYERS];
uniform float u_saturation[HERD_FILTER_LAYERS];
layout(location = 0) out vec4 o_colour;

// The program is specialised by defines (ColourFilterPass compiles one per combination in use):
// a software rasteriser runs both sides of a branch unless a whole block of texels agrees, so how
// each input is read is decided here, not per texel.
//   HERD_SOURCE     how the source is read at `texel` / `uv`: texelFetch when it has the target's
//                   size, else texture()
//   HERD_COVERAGE   where alpha comes from: a position map's alpha (full-screen) or 1 (mesh drawn)
//   HERD_DILATE     read every input at the texel the DilationMap names (itself on the charts, the
//                   nearest covered texel in the margin): the seam dilation folded into this pass
//   HERD_MASK_i     layer i's mask value (1.0 without a mask); layer i exists when it is defined.
//                   A mask joining several textures (the TextureBlender's job, fused here) ends in
//                   herd_r8(), the rounding of the blender's r8 target, so both paths agree.
#ifndef HERD_SOURCE
#define HERD_SOURCE texture(u_source, uv).rgb
#endif
#ifndef HERD_COVERAGE
#define HERD_COVERAGE 1.0
#endif

float herd_r8(float v) { return roundEven(clamp(v, 0.0, 1.0) * 255.0) / 255.0; }

vec3 herd_filter(vec3 c, float lightness, float saturation) {
  float brightness = 0.25 * lightness;
  float contrast = 0.40 * lightness + 1.0;
  vec3 bc = clamp((c - 0.5) * contrast + 0.5 + brightness, 0.0, 1.0);
  // S += saturation in HSV without the round trip: hue and value stay, so every channel's
  // distance below V scales by S'/S. A grey texel has hue 0 in the round trip (rgb_to_hsv, hsv_to_rgb of
  // the CPU reference), which gives V·(1, 1 − S', 1 − S').
  float v = max(bc.r, max(bc.g, bc.b));
  float delta = v - min(bc.r, min(bc.g, bc.b));
  float s = v > 0.0 ? delta / v : 0.0;
  float s2 = clamp(s + saturation, 0.0, 1.0);
  vec3 out_rgb = delta > 0.0 ? v - (v - bc) * (s2 * v / delta) : v * vec3(1.0, 1.0 - s2, 1.0 - s2);
  return clamp(out_rgb, 0.0, 1.0);
}

// A layer whose mask is 0 leaves the colour as it is (mix(c, f, 0) = c): skipped, so a texel
// block outside every mask costs only the mask reads.
#define HERD_APPLY(i, mask)                                                 \
  {                                                                         \
    float m = mask;                                                         \
    if (m > 0.0) c = mix(c, herd_filter(c, u_lightness[i], u_saturation[i]), m); \
  }

void main() {
#ifdef HERD_DILATE
  ivec2 self = ivec2(gl_FragCoord.xy);
  uvec2 mapped = texelFetch(u_dilation, self, 0).xy;
  bool beyond = mapped.x == 0xffffu;
  ivec2 texel = beyond ? self : ivec2(mapped);
  // v_uv plus the texel offset: on the charts exactly the undilated pass's coordinate.
  vec2 uv = v_uv + vec2(texel - self) / vec2(textureSize(u_dilation, 0));
  float coverage = beyond ? 0.0 : 1.0;
#else
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec2 uv = v_uv;
  float coverage = HERD_COVERAGE;
#endif
  vec3 c = HERD_SOURCE;
#ifdef HERD_MASK_0
  HERD_APPLY(0, HERD_MASK_0);
#endif
#ifdef HERD_MASK_1
  HERD_APPLY(1, HERD_MASK_1);
#endif
#ifdef HERD_MASK_2
  HERD_APPLY(2, HERD_MASK_2);
#endif
#ifdef HERD_MASK_3
  HERD_APPLY(3, HERD_MASK_3);
#endif
#ifdef HERD_MASK_4
  HERD_APPLY(4, HERD_MASK_4);
#endif
#ifdef HERD_MASK_5
  HERD_APPLY(5, HERD_MASK_5);
#endif
#ifdef HERD_MASK_6
  HERD_APPLY(6, HERD_MASK_6);
#endif
#ifdef HERD_MASK_7
  HERD_APPLY(7, HERD_MASK_7);
#endif
  o_colour = vec4(c, coverage);
}
