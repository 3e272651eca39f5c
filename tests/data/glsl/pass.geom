#version 330 core
// A geometry stage that passes each triangle through unchanged, for
// shade=glsl's geom=: with gooch.vert and gooch_geom.frag it draws
// gooch.pixel's frames.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 v_normal[];
out vec3 g_normal;
void main() {
    for (int i = 0; i < 3; i++) {
        g_normal = v_normal[i];
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
