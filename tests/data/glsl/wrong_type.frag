// Declares the harness's u_light with another type than it sets (vec3):
// the row fails naming the uniform and both types.
in vec3 v_normal;
uniform vec4 u_light;
out vec4 frag_color;
void main() { frag_color = vec4(v_normal, 1.0) * u_light; }
