#version 450 core
// Pass (b) in one gather through a DilationMap: covered texels are copied, a margin texel takes
// the colour of the covered texel the map names (and becomes covered), texels past the margin
// stay as they are (uncovered).
uniform sampler2D u_source;
uniform usampler2D u_map;  // rg16ui: source texel; x = 0xffff past the margin
layout(location = 0) out vec4 o_colour;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  uvec2 m = texelFetch(u_map, p, 0).xy;
  if (m.x == 0xffffu) {
    o_colour = texelFetch(u_source, p, 0);
  } else {
    o_colour = vec4(texelFetch(u_source, ivec2(m), 0).rgb, 1.0);
  }
}
