#version 450 core
// Pass (b), one iteration of seam dilation (seed 4.2.1): a texel outside the UV charts
// (alpha < 0.5) with covered neighbours takes the mean of their colours and becomes covered;
// covered texels pass through unchanged. N iterations fill an N-texel margin.
uniform sampler2D u_source;
layout(location = 0) out vec4 o_colour;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 centre = texelFetch(u_source, p, 0);
  if (centre.a >= 0.5) {
    o_colour = centre;
    return;
  }
  ivec2 last = textureSize(u_source, 0) - 1;
  vec3 sum = vec3(0.0);
  float count = 0.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 q = p + ivec2(dx, dy);
      if ((dx == 0 && dy == 0) || any(lessThan(q, ivec2(0))) || any(greaterThan(q, last))) continue;
      vec4 n = texelFetch(u_source, q, 0);
      if (n.a >= 0.5) {
        sum += n.rgb;
        count += 1.0;
      }
    }
  }
  o_colour = count > 0.0 ? vec4(sum / count, 1.0) : centre;
}
