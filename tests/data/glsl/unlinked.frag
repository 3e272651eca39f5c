// Compiles, but does not link: a fragment stage without main().
out vec4 frag_color;
vec4 shade() { return vec4(1.0); }
