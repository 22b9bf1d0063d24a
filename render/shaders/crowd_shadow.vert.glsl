#version 450 core
// A soft elliptical blob shadow on the ground under each instance: centred where the root joint
// (joint 0, which carries the root motion) takes the footprint's centre, oriented by the
// instance's heading.

layout(std430, binding = 0) readonly buffer Palettes { mat4 palettes[]; };
layout(std430, binding = 1) readonly buffer Transforms { mat4 transforms[]; };

layout(location = 0) uniform mat4 view_projection;
layout(location = 1) uniform int joint_count;
layout(location = 2) uniform vec3 footprint_centre;  // bind pose, model space, y = 0
layout(location = 3) uniform vec2 radii;              // along model x and z

out vec2 local;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  mat4 world = transforms[gl_InstanceID] * palettes[gl_InstanceID * joint_count];
  vec3 centre = (world * vec4(footprint_centre, 1.0)).xyz;
  vec3 x_axis = (world * vec4(1, 0, 0, 0)).xyz;
  vec3 z_axis = (world * vec4(0, 0, 1, 0)).xyz;
  vec2 side = length(x_axis.xz) > 1e-4 ? normalize(x_axis.xz) : vec2(1, 0);
  vec2 ahead = length(z_axis.xz) > 1e-4 ? normalize(z_axis.xz) : vec2(0, 1);
  local = corners[gl_VertexID];
  vec2 xz = centre.xz + side * local.x * radii.x + ahead * local.y * radii.y;
  // Lifted a little so it wins the depth test against the ground without polygon offset.
  gl_Position = view_projection * vec4(xz.x, 0.004, xz.y, 1.0);
}
