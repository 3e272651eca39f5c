// Does not compile: the test checks that the row names this file and
// carries the driver's log.
out vec4 frag_color;
void main() {
    frag_color = vec4(undeclared_thing, 1.0);
}
