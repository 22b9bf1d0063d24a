#version 450 core
// A full-screen triangle on the far plane; the fragment shader turns it into view directions.

out vec2 ndc;

void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  ndc = corner * 2.0 - 1.0;
  gl_Position = vec4(ndc, 1.0, 1.0);
}
