// gooch.pixel's vertex stage (algorithms/surface.c, npr_normal_vs) as a
// user's file for shade=glsl: no #version line, so it is compiled as
// GLSL 330 core. The test compares its frames with gooch.pixel's.
in vec3 a_position;
in vec3 a_normal;
uniform mat4 u_mvp;
out vec3 v_normal;
void main() {
    v_normal = a_normal;
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
