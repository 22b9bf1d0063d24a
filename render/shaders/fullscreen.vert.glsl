#version 450 core
// A triangle covering the whole viewport, from gl_VertexID alone (draw 3 vertices, no buffers):
// glBindVertexArray(any empty VAO); glDrawArrays(GL_TRIANGLES, 0, 3).
// uv runs 0..1 across the viewport, with uv.y = 0 on texture row 0.

out vec2 uv;

void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  uv = corner;
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
