#version 450 core
// LineOverlay: world-space points to clip space.

layout(location = 0) in vec3 position;

layout(location = 0) uniform mat4 view_projection;
layout(location = 1) uniform float point_size;

void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  gl_PointSize = point_size;
}
