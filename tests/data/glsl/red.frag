// A fragment stage that paints every pixel red: the viewer's test edits
// a cell's shader into this one and sees the picture change.
out vec4 frag_color;
void main() { frag_color = vec4(1.0, 0.0, 0.0, 1.0); }
