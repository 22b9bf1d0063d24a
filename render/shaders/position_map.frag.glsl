#version 450 core
// The mesh's bind-pose position per texel, alpha = 1 on the UV charts (the target is cleared to
// 0): drawn once per size, then the full-screen passes read it instead of redrawing the mesh.
in vec2 v_uv;
in vec3 v_position;
layout(location = 0) out vec4 o_position;
void main() { o_position = vec4(v_position, 1.0); }
