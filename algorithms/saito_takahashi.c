/*
 * The image-space line filter of Saito and Takahashi 1990
 * ("Comprehensible rendering of 3-D shapes", SIGGRAPH 90):
 * saito_takahashi.h says what it computes.
 */
#include "saito_takahashi.h"

#include <math.h>

const char npr_st_gbuffer_vs[] =
    "in vec3 a_position;\n"
    "uniform mat4 u_mvp;\n"
    "uniform mat4 u_view;\n"
    "out vec3 v_view;\n"
    "void main() {\n"
    "    v_view = (u_view * vec4(a_position, 1.0)).xyz;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

/* The derivatives of a linear varying are exact within a triangle, so the
 * normal is the face's plane; it faces the viewer whatever the winding. */
const char npr_st_gbuffer_fs[] =
    "in vec3 v_view;\n"
    "uniform int u_ortho;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    vec3 c = cross(dFdx(v_view), dFdy(v_view));\n"
    "    float len = length(c);\n"
    "    float z = -v_view.z;\n"
    "    frag_color = vec4(len > 0.0 ? c / len : vec3(0.0),\n"
    "                      u_ortho != 0 ? z : 1.0 / z);\n"
    "}\n";

/* One triangle over the whole viewport, from gl_VertexID alone. */
const char npr_st_composite_vs[] =
    "void main() {\n"
    "    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0,\n"
    "                  gl_VertexID == 2 ? 3.0 : -1.0);\n"
    "    gl_Position = vec4(p, 0.0, 1.0);\n"
    "}\n";

const char npr_st_composite_fs[] =
    "uniform sampler2D u_gbuffer;\n"
    "uniform float u_depth_threshold;\n"
    "uniform float u_cos_normal;\n"
    "uniform float u_reach;\n"
    "uniform vec3 u_color;\n"
    "out vec4 frag_color;\n"
    "ivec2 last;\n"
    "vec4 at(ivec2 p) {\n"
    "    return texelFetch(u_gbuffer, clamp(p, ivec2(0), last), 0);\n"
    "}\n"
    "bool depth_step(float a, float c, float b) {\n"
    "    return abs(a + b - 2.0 * c) >\n"
    "           u_depth_threshold * max(max(a, b), c);\n"
    "}\n"
    /* Zero normals (background, or a face seen exactly edge-on) take part
     * in no normal test. */
    "bool normal_step(vec3 a, vec3 b) {\n"
    "    return dot(a, a) > 0.0 && dot(b, b) > 0.0 &&\n"
    "           dot(a, b) < u_cos_normal;\n"
    "}\n"
    "bool marked(ivec2 p) {\n"
    "    vec4 c = at(p);\n"
    "    vec4 l = at(p - ivec2(1, 0)), r = at(p + ivec2(1, 0));\n"
    "    vec4 d = at(p - ivec2(0, 1)), u = at(p + ivec2(0, 1));\n"
    "    return depth_step(l.w, c.w, r.w) || depth_step(d.w, c.w, u.w) ||\n"
    "           normal_step(c.xyz, l.xyz) || normal_step(c.xyz, r.xyz) ||\n"
    "           normal_step(c.xyz, d.xyz) || normal_step(c.xyz, u.xyz);\n"
    "}\n"
    "void main() {\n"
    "    last = textureSize(u_gbuffer, 0) - 1;\n"
    "    ivec2 p = ivec2(gl_FragCoord.xy);\n"
    "    int n = int(u_reach);\n"
    "    for (int dy = -n; dy <= n; dy++)\n"
    "        for (int dx = -n; dx <= n; dx++)\n"
    "            if (float(dx * dx + dy * dy) <= u_reach * u_reach &&\n"
    "                marked(p + ivec2(dx, dy))) {\n"
    "                frag_color = vec4(u_color, 1.0);\n"
    "                return;\n"
    "            }\n"
    "    discard;\n"
    "}\n";

float npr_st_cos_normal(double degrees)
{
    return (float)cos(degrees * 3.14159265358979323846 / 180.0);
}

float npr_st_reach(float width)
{
    float reach = 0.5f * width - 1.0f;
    return reach > 0.0f ? reach : 0.0f;
}
