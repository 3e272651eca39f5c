#version 330 core
// gooch.frag reading the geometry stage's g_normal (pass.geom):
// cool-to-warm from the renormalised interpolated normal. u_cool and
// u_warm are set by the spec's u_cool= and u_warm= keys; without them
// they keep these initialisers, gooch.pixel's defaults (#3045b5, #f2c84b).
in vec3 g_normal;
uniform vec3 u_light;
uniform vec3 u_cool = vec3(48.0, 69.0, 181.0) / 255.0;
uniform vec3 u_warm = vec3(242.0, 200.0, 75.0) / 255.0;
out vec4 frag_color;
void main() {
    float len = length(g_normal);
    vec3 n = len > 0.0 ? g_normal / len : vec3(0.0, 0.0, 1.0);
    float t = 0.5 * (1.0 + clamp(dot(n, u_light), -1.0, 1.0));
    frag_color = vec4(mix(u_cool, u_warm, t), 1.0);
}
