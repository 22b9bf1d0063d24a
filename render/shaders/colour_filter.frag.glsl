#version 450 core
// Pass (d): colour filters (seed ch. 2) applied in order, each through its mask:
//   brightness = 0.25·lightness, contrast = 0.40·lightness + 1,
//   c' = (c − 0.5)·contrast + 0.5 + brightness, then S += saturation in HSV,
//   out = mix(c, filtered, mask).
// Alpha is the chart coverage: through the dilation map it is the map's (1 on the charts and the
// margin, 0 past it, on a target cleared to 0 first); without the map it comes from the
// position map's alpha.
#ifndef HERD_MASK_UNITS
#define HERD_MASK_UNITS 8
#endif
in vec2 v_uv;
in vec3 v_position;
uniform sampler2D u_source;                 // unit 0
uniform sampler2D u_coverage;               // unit 1 (full-screen without dilation)
uniform usampler2D u_dilation;              // unit 1 (with HERD_DILATE): DilationMap, rg16ui
uniform sampler2D u_masks[HERD_MASK_UNITS];  // units 2, 3, ...
#ifndef HERD_GATHER
// f_filter[i] and f_select[i]; main() unrolls HERD_FILTER_LAYERS layers.
#include "filter_parameters.glsl"
#endif
layout(location = 0) out vec4 o_colour;

// The program is specialised by defines (ColourFilterPass compiles one per combination in use):
// a software rasteriser runs both sides of a branch (lane masks), so how each input is read, and
// which tiles need the dilation map at all, is decided here, not per texel.
//   HERD_SOURCE     how the source (RGBA: a mask may sit in a channel of it, read as `source`) is
//                   read at `texel` / `uv`: texelFetch when it has the target's
//                   size, else texture()
//   HERD_COVERAGE   where alpha comes from without the map: a position map's alpha
//   HERD_DILATE     read every input at the texel the DilationMap names (itself on the charts, the
//                   nearest covered texel in the margin): the seam dilation folded into this pass
//   HERD_INTERIOR   a DilationMap tile wholly inside a chart: no map to read, every texel covered
//   HERD_GATHER     a DilationMap tile of margin only, drawn after the others behind a texture
//                   barrier: copy the filtered texel the map names from the target itself
//   HERD_MASK_i     layer i's mask value (1.0 without a mask); layer i exists when it is defined.
//                   A mask multiplied by image masks as it is read ends in herd_r8(), the
//                   rounding of the TextureBlender's r8 target, as if the blender had made it.
//                   With HERD_SELECT (masks made ahead, ColourFilterPass::apply) layer
//                   i's mask is a channel of the texture at its unit, picked by f_select[i]: the
//                   program depends on the number of layers only, not on which layer has which
//                   mask, and a tiled draw runs it with just the layers that reach its tiles.
#ifndef HERD_SOURCE
#define HERD_SOURCE texture(u_source, uv)
#endif
#ifndef HERD_COVERAGE
#define HERD_COVERAGE 1.0
#endif
#include "rounding.glsl"

// The filter with brightness and contrast folded into c·contrast + offset (offset = 0.5 +
// brightness − 0.5·contrast, from the CPU), then S += saturation in HSV without the round trip:
// hue and value stay, so every channel's distance below V scales by k = S'/S, and with
// r = V/Δ = 1/S that is clamp(S + saturation, 0, 1)·r = clamp(1 + saturation·r, 0, r): one
// division. A grey texel has hue 0 in the round trip (rgb_to_hsv, hsv_to_rgb of the CPU
// reference), which gives V·(1, 1 − S', 1 − S'). No clamp at the end: 0 ≤ k ≤ r keeps every
// channel within [0, V] (to the last bit: the next layer clamps, and so does the 8-bit target).
vec3 herd_filter(vec3 c, float contrast, float offset, float saturation) {
  vec3 bc = clamp(c * contrast + offset, 0.0, 1.0);
  float v = max(bc.r, max(bc.g, bc.b));
  float delta = v - min(bc.r, min(bc.g, bc.b));
  float r = v / delta;
  float k = clamp(1.0 + saturation * r, 0.0, r);
  float grey = 1.0 - clamp(saturation, 0.0, 1.0);
  vec3 out_rgb = delta > 0.0 ? v - (v - bc) * k : v * vec3(1.0, grey, grey);
  return out_rgb;
}

// Every layer is computed everywhere and blended by its mask (mix(c, f, 0) = c): llvmpipe runs
// both sides of a branch with lane masks, so skipping where the mask is 0 costs more than it saves.
#define HERD_APPLY(i, mask) c = mix(c, herd_filter(c, f_filter[i].x, f_filter[i].y, f_filter[i].z), mask);

void main() {
#if defined(HERD_GATHER)
  // A margin-only tile, drawn after the tiles holding charts: u_source is the target itself
  // (behind a texture barrier), and each texel copies the filtered texel the map names.
  uvec2 source_texel = texelFetch(u_dilation, ivec2(gl_FragCoord.xy), 0).xy;
  o_colour = source_texel.x == 0xffffu ? vec4(0.0) : vec4(texelFetch(u_source, ivec2(source_texel), 0).rgb, 1.0);
  return;
#endif
#if defined(HERD_INTERIOR)
  // A tile wholly inside a chart: every texel maps to itself and is covered.
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec2 uv = v_uv;
  float coverage = 1.0;
#elif defined(HERD_DILATE)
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
  vec4 source = HERD_SOURCE;
  vec3 c = source.rgb;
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
#if defined(HERD_DILATE)
  // Past the margin the texel stays as cleared (0), as the margin gather leaves it.
  o_colour = beyond ? vec4(0.0) : vec4(c, coverage);
#else
  o_colour = vec4(c, coverage);
#endif
}
