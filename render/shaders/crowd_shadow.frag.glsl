#version 450 core

in vec2 local;

layout(location = 4) uniform float strength;

out vec4 colour;

void main() {
  float r = length(local);
  colour = vec4(0.0, 0.0, 0.0, strength * (1.0 - smoothstep(0.35, 1.0, r)));
}
