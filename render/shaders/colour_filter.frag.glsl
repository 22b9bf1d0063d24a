#version 450 core
// Pass (d): colour filters (seed ch. 2) applied in order, each through its mask:
//   brightness = 0.25·lightness, contrast = 0.40·lightness + 1,
//   c' = (c − 0.5)·contrast + 0.5 + brightness, then S += saturation in HSV,
//   out = mix(c, filtered, mask).
// Alpha is the chart coverage the dilation pass reads: drawn over the mesh in UV space it is 1
// where the mesh lands (the target is cleared to 0 first); drawn full-screen it comes from the
// position map's alpha.
#define HERD_FILTER_LAYERS 8  // ColourFilterPass::max_layers; main() unrolls this many
in vec2 v_uv;
in vec3 v_position;
uniform sampler2D u_source;
uniform sampler2D u_masks[HERD_FILTER_LAYERS];
uniform sampler2D u_coverage;
uniform float u_lightness[HERD_FILTER_LAYERS];
uniform float u_saturation[HERD_FILTER_LAYERS];
layout(location = 0) out vec4 o_colour;

// The program is specialised by defines (ColourFilterPass compiles one per combination in use):
// a software rasteriser runs both sides of a branch, so nothing is decided per texel here.
//   HERD_SOURCE     how the source is read: texelFetch when it has the target's size, else texture()
//   HERD_COVERAGE   where alpha comes from: a position map's alpha (full-screen) or 1 (mesh drawn)
//   HERD_MASK_i     layer i's mask value (1.0 without a mask); layer i exists when it is defined
#ifndef HERD_SOURCE
#define HERD_SOURCE texture(u_source, v_uv).rgb
#endif
#ifndef HERD_COVERAGE
#define HERD_COVERAGE 1.0
#endif

vec3 herd_rgb_to_hsv(vec3 c) {
  float hi = max(c.r, max(c.g, c.b));
  float lo = min(c.r, min(c.g, c.b));
  float delta = hi - lo;
  float h = 0.0;
  if (delta > 0.0) {
    if (hi == c.r) {
      h = (c.g - c.b) / delta;
      if (h < 0.0) h += 6.0;
    } else if (hi == c.g) {
      h = (c.b - c.r) / delta + 2.0;
    } else {
      h = (c.r - c.g) / delta + 4.0;
    }
    h /= 6.0;
  }
  float s = hi > 0.0 ? delta / hi : 0.0;
  return vec3(h, s, hi);
}

vec3 herd_hsv_to_rgb(vec3 hsv) {
  vec3 k = clamp(abs(fract(vec3(hsv.x) + vec3(1.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0);
  return hsv.z * mix(vec3(1.0), k, hsv.y);
}

vec3 herd_filter(vec3 c, float lightness, float saturation) {
  float brightness = 0.25 * lightness;
  float contrast = 0.40 * lightness + 1.0;
  vec3 bc = clamp((c - 0.5) * contrast + 0.5 + brightness, 0.0, 1.0);
  vec3 hsv = herd_rgb_to_hsv(bc);
  hsv.y = clamp(hsv.y + saturation, 0.0, 1.0);
  return clamp(herd_hsv_to_rgb(hsv), 0.0, 1.0);
}

#define HERD_APPLY(i, mask) c = mix(c, herd_filter(c, u_lightness[i], u_saturation[i]), mask)

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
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
  o_colour = vec4(c, HERD_COVERAGE);
}
