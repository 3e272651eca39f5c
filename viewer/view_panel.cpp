/*
 * The viewer's panel in Dear ImGui 1.86 (view_panel.h): the 2004 program's
 * sub-window (High and Low colours, the shading slider, the cel ramp, the
 * crease threshold, a file box), a widget for every parameter of the
 * variants shown, made from their npr_param_def tables, and the numbers.
 * Every change it makes is a call into view_panel_model.c.
 */
#include "view_panel.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>

/* GLFW must not include GL/gl.h: algorithms/gl.h has the GL types */
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

static bool focus_file_box;
/* The panel's edges in framebuffer pixels, as npr_panel_extent gives them;
 * drawn: whether the last frame showed it. */
static int extent_x0, extent_x1;
static bool drawn;

extern "C" int npr_panel_init(GLFWwindow *w)
{
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; /* no imgui.ini in the cwd */
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(w, true))
        return -1;
    return ImGui_ImplOpenGL3_Init("#version 330") ? 0 : -1;
}

extern "C" int npr_panel_extent(int *x0, int *x1)
{
    if (!drawn)
        return 0;
    *x0 = extent_x0;
    *x1 = extent_x1;
    return 1;
}

extern "C" void npr_panel_shutdown(void)
{
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

extern "C" int npr_panel_wants_keyboard(void)
{
    return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard;
}

extern "C" void npr_panel_focus_file_box(void) { focus_file_box = true; }

extern "C" void npr_panel_add_char(unsigned c)
{
    ImGui::GetIO().AddInputCharacter(c);
}

static void numbers(npr_viewer *v)
{
    static float ft[NPR_PANEL_HISTORY];
    double ms[5], drawn, segments, tested;
    npr_viewp_medians(v, ms);
    int n = npr_viewp_frame_times(v, ft, NPR_PANEL_HISTORY);
    ImGui::Text("%.1f fps (%.2f ms median frame, as `run` times it)",
                ms[0] > 0 ? 1000.0 / ms[0] : 0.0, ms[0]);
    ImGui::PlotLines("##ft", ft, n, 0, "frame ms", 0.0f, FLT_MAX,
                     ImVec2(0, 60));
    ImGui::Text("cpu_ms %.2f; untimed: blit %.2f, panel %.2f, swap %.2f",
                ms[1], ms[2], ms[3], ms[4]);
    double fl, sd, cost;
    int on;
    int known = npr_viewp_stability(v, &fl, &sd, &cost, &on);
    bool b = on != 0;
    if (ImGui::Checkbox("live stability", &b))
        npr_viewp_set_stability(v, b);
    if (known) {
        ImGui::SameLine();
        if (sd >= 0)
            ImGui::Text("flicker %.4f shower_door %.2f", fl, sd);
        else
            ImGui::Text("flicker %.4f (nothing moves)", fl);
        ImGui::Text("  computing them: %.1f ms a frame, untimed", cost);
    }
    npr_viewp_edges(v, &drawn, &segments, &tested);
    if (drawn >= 0)
        ImGui::Text("edges drawn %.0f", drawn);
    if (segments >= 0) {
        if (drawn >= 0)
            ImGui::SameLine();
        ImGui::Text("segments drawn %.0f", segments);
    }
    if (tested >= 0)
        /* edges for silhouettes, faces for lines inside faces: each line
         * variant's share, added (runs.csv's edges_tested) */
        ImGui::Text("tested %.1f%% (edges or faces, added)", 100.0 * tested);
}

/* The 2004 sub-window: High/Low, the shading slider, the ramp, creases. */
static void sub_window(npr_viewer *v)
{
    float hi[3], lo[3];
    if (npr_viewp_ends(v, hi, lo)) {
        bool a = ImGui::ColorEdit3("High", hi, ImGuiColorEditFlags_NoInputs);
        ImGui::SameLine();
        bool b = ImGui::ColorEdit3("Low", lo, ImGuiColorEditFlags_NoInputs);
        if (a || b)
            npr_viewp_set_ends(v, hi, lo);
    }
    int max;
    char label[96];
    int pos = npr_viewp_shading(v, &max, label, sizeof label);
    int s = pos < 0 ? 0 : pos > max ? max : pos;
    if (ImGui::SliderInt("Shading", &s, 0, max, label) && s != pos)
        npr_viewp_set_shading(v, s);
    float az, el;
    npr_viewp_light(v, &az, &el);
    bool la = ImGui::SliderFloat("Light azimuth", &az, -180.0f, 180.0f,
                                 "%.0f deg");
    bool le = ImGui::SliderFloat("Light elevation", &el, -90.0f, 90.0f,
                                 "%.0f deg");
    if (la || le) /* no setup: the frame reads the light afresh */
        npr_viewp_set_light(v, az, el);
    static float ramp[256][3];
    int bands = npr_viewp_ramp(v, ramp, 256);
    static int band_open = -1;
    for (int k = 0; k < bands && bands <= 32; k++) {
        ImGui::PushID(k);
        if (k)
            ImGui::SameLine(0, 0);
        ImVec4 c(ramp[k][0], ramp[k][1], ramp[k][2], 1.0f);
        if (ImGui::ColorButton("band", c, ImGuiColorEditFlags_NoTooltip,
                               ImVec2(220.0f / bands, 18))) {
            band_open = k;
            ImGui::OpenPopup("band colour");
        }
        if (band_open == k && ImGui::BeginPopup("band colour")) {
            if (ImGui::ColorPicker3("##pick", ramp[k]))
                npr_viewp_set_band(v, k, ramp[k]);
            ImGui::EndPopup();
        }
        ImGui::PopID();
    }
    long count;
    double crease = npr_viewp_crease(v, &count);
    static float c;
    static bool dragging;
    if (crease >= 0) {
        if (!dragging)
            c = (float)crease;
        ImGui::SliderFloat("Crease", &c, 0.0f, 180.0f, "%.0f deg");
        dragging = ImGui::IsItemActive();
        /* applied on release: each value re-runs the line variant's setup */
        if (ImGui::IsItemDeactivatedAfterEdit())
            npr_viewp_set_crease(v, c);
        ImGui::SameLine();
        ImGui::Text("%ld edges", count);
    }
}

/* One widget for parameter i, from its table entry. */
static void param_widget(npr_viewer *v, int i)
{
    npr_panel_param p;
    npr_viewp_param(v, i, &p);
    char id[160], text[256];
    std::snprintf(id, sizeof id, "%s##%s", p.name, p.variant);
    std::snprintf(text, sizeof text, "%s", p.text);
    bool changed = false;
    /* A slider being dragged holds its own value, applied on release:
     * each value re-runs the variant's setup. */
    static int editing = -1;
    static double held;
    if (p.type == NPR_PANEL_INT) {
        int x = editing == i ? (int)held : (int)p.i;
        if (p.max - p.min <= 1000)
            ImGui::SliderInt(id, &x, (int)p.min, (int)p.max);
        else
            ImGui::InputInt(id, &x);
        held = x;
        std::snprintf(text, sizeof text, "%d", x);
    } else if (p.type == NPR_PANEL_FLOAT) {
        float x = editing == i ? (float)held : (float)p.f;
        /* A range of 1000 or more (the line families' thresholds and
         * fades, 0..1000 with defaults near 0.1) is logarithmic, so that
         * dragging reaches the values that matter; ctrl+click types one. */
        if (p.max - p.min >= 1000.0)
            ImGui::SliderFloat(id, &x, (float)p.min, (float)p.max, "%.4g",
                               ImGuiSliderFlags_Logarithmic);
        else
            ImGui::SliderFloat(id, &x, (float)p.min, (float)p.max);
        held = x;
        std::snprintf(text, sizeof text, "%.6g", x);
    }
    if (p.type == NPR_PANEL_INT || p.type == NPR_PANEL_FLOAT) {
        if (ImGui::IsItemActive())
            editing = i;
        else if (editing == i)
            editing = -1;
        changed = ImGui::IsItemDeactivatedAfterEdit();
    } else if (p.type == NPR_PANEL_COLOR) {
        float c[3] = {p.rgb[0], p.rgb[1], p.rgb[2]};
        changed = ImGui::ColorEdit3(id, c, ImGuiColorEditFlags_NoInputs);
        int r = (int)lrintf(c[0] * 255), g = (int)lrintf(c[1] * 255),
            b = (int)lrintf(c[2] * 255);
        std::snprintf(text, sizeof text, "#%02x%02x%02x", r, g, b);
    } else if (p.type == NPR_PANEL_ENUM) {
        if (ImGui::BeginCombo(id, p.text)) {
            for (const char *c = p.choices; c && *c;) {
                size_t len = std::strcspn(c, "|");
                char choice[64];
                std::snprintf(choice, sizeof choice, "%.*s", (int)len, c);
                if (ImGui::Selectable(choice, std::strcmp(choice, p.text) ==
                                                  0)) {
                    std::snprintf(text, sizeof text, "%s", choice);
                    changed = true;
                }
                c += len + (c[len] == '|');
            }
            ImGui::EndCombo();
        }
    } else {
        ImGui::InputText(id, text, sizeof text);
        changed = ImGui::IsItemDeactivatedAfterEdit();
    }
    if (p.help && ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", p.help);
    if (changed)
        npr_viewp_param_set(v, i, text);
}

static void file_box(npr_viewer *v)
{
    size_t n;
    char *box = npr_viewp_file_box(v, &n);
    if (focus_file_box) {
        ImGui::SetKeyboardFocusHere();
        focus_file_box = false;
    }
    const ImGuiInputTextFlags on_enter = ImGuiInputTextFlags_EnterReturnsTrue;
    bool enter = ImGui::InputTextWithHint("##file", "a model file or name",
                                          box, n, on_enter);
    ImGui::SameLine();
    if (ImGui::Button("Open") || enter)
        npr_viewp_open_file(v);
}

static void buttons(npr_viewer *v)
{
    if (ImGui::Button("Copy spec"))
        npr_viewp_action(v, "k");
    ImGui::SameLine();
    if (ImGui::Button("Screenshot"))
        npr_viewp_action(v, "p");
    ImGui::SameLine();
    if (ImGui::Button(npr_viewp_recording(v) ? "Stop recording" : "Record"))
        npr_viewp_action(v, "f");
    const char *spec = npr_viewp_spec(v);
    if (spec[0])
        ImGui::TextWrapped("%s", spec);
}

extern "C" void npr_panel_frame(npr_viewer *v, int shown)
{
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    drawn = shown;
    if (shown) {
        ImGui::SetNextWindowPos(ImVec2(NPR_PANEL_X, 8),
                                ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(NPR_PANEL_WIDTH, 0),
                                 ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.85f);
        bool expanded = ImGui::Begin("nprbench view (h hides)");
        /* where it is now, moved or resized by the mouse included */
        float scale = ImGui::GetIO().DisplayFramebufferScale.x;
        ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
        extent_x0 = (int)std::lround(pos.x * scale);
        extent_x1 =
            expanded ? (int)std::lround((pos.x + size.x) * scale) : 0;
        ImGui::TextWrapped("%s", npr_viewp_title(v));
        int err;
        const char *msg = npr_viewp_message(v, &err);
        if (msg[0])
            ImGui::TextColored(err ? ImVec4(1, 0.4f, 0.4f, 1)
                                   : ImVec4(0.7f, 1, 0.7f, 1),
                               "%s", msg);
        const char *loading;
        double secs;
        if (npr_viewp_loading(v, &loading, &secs)) {
            char what[300];
            std::snprintf(what, sizeof what, "loading %s, %.1f s", loading,
                          secs);
            /* how long a load takes is not known: the bar sweeps */
            ImGui::ProgressBar((float)std::fmod(secs, 1.0), ImVec2(-1, 0),
                               what);
        }
        numbers(v);
        ImGui::Separator();
        sub_window(v);
        file_box(v);
        if (ImGui::CollapsingHeader("Parameters",
                                    ImGuiTreeNodeFlags_DefaultOpen))
            for (int i = 0; i < npr_viewp_param_count(v); i++)
                param_widget(v, i);
        buttons(v);
        ImGui::End();
    }
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}
