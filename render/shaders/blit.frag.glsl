#version 450 core
// Copies level `level` of the texture on unit 0, texel for texel when the viewport matches its size.

layout(binding = 0) uniform sampler2D source;
layout(location = 0) uniform int level;

in vec2 uv;
layout(location = 0) out vec4 colour;

void main() {
  colour = texelFetch(source, ivec2(gl_FragCoord.xy), level);
}
