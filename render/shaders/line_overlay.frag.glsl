#version 450 core
// LineOverlay: one flat colour, already sRGB.

layout(location = 2) uniform vec3 line_colour;

out vec4 colour;

void main() { colour = vec4(line_colour, 1.0); }
