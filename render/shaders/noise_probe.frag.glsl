#version 450 core
// Raw simplex noise on a plane of sample points: p = origin + x·step_x + y·step_y for texel
// (x, y). Lets tests compare the GLSL noise with the CPU reference, unquantised (R32F).
#include "noise.glsl"
uniform vec3 u_origin;
uniform vec3 u_step_x;
uniform vec3 u_step_y;
layout(location = 0) out vec4 o_noise;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  precise vec3 p = u_origin + float(texel.x) * u_step_x + float(texel.y) * u_step_y;
  o_noise = vec4(herd_snoise(p), 0.0, 0.0, 1.0);
}
