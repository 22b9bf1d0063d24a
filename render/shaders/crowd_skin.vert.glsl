#version 450 core
// Skinned, instanced, one draw per level of detail: the draw's instance gl_InstanceID is instance
// i = order[first_instance + gl_InstanceID] of the frame (the frame's instances sorted by level),
// which takes its joint matrices from palettes[i * joint_count + joint] and its placement from
// transforms[i].

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in uvec4 joints;
layout(location = 4) in vec4 weights;

layout(std430, binding = 0) readonly buffer Palettes { mat4 palettes[]; };
layout(std430, binding = 1) readonly buffer Transforms { mat4 transforms[]; };
layout(std430, binding = 2) readonly buffer Layers { uint layers[]; };
layout(std430, binding = 3) readonly buffer Order { uint order[]; };

layout(location = 0) uniform mat4 view_projection;
layout(location = 1) uniform int joint_count;
layout(location = 10) uniform uint first_instance;

out vec3 world_position;
out vec3 world_normal;
out vec2 texture_uv;
flat out uint texture_layer;

void main() {
  uint instance = order[first_instance + uint(gl_InstanceID)];
  int base = int(instance) * joint_count;
  mat4 skin = weights.x * palettes[base + int(joints.x)] + weights.y * palettes[base + int(joints.y)] +
              weights.z * palettes[base + int(joints.z)] + weights.w * palettes[base + int(joints.w)];
  mat4 world = transforms[instance] * skin;
  vec4 p = world * vec4(position, 1.0);
  world_position = p.xyz;
  // Palettes carry rotation and mild scale; the fragment shader renormalises.
  world_normal = mat3(world) * normal;
  texture_uv = uv;
  texture_layer = layers[instance];
  gl_Position = view_projection * p;
}
