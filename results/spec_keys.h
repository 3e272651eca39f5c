/*
 * The harness's keys: the one table that declares every key a spec may
 * give besides the variants' own, each with its attributes. harness/spec.h
 * parses cells by it; results/ reads the attributes of the keys that
 * runs.csv's spec column names.
 *
 * Why it lives here, in results/: two readers of the spec column need the
 * attributes (compare matches cells without the untimed keys, labels leave
 * out the hidden ones), and results/ cannot include harness/. Handing the
 * attributes down instead would thread a table through every caller of
 * npr_label_cells and npr_compare_main, in harness/ and tests alike; a
 * table in the lowest layer that reads it is one line per key and nothing
 * to pass. results/ expands only the name and attribute columns
 * (npr_spec_keys, spec_text.h). The type, range, choices and help columns
 * name macros of harness/ and variants/ (NPR_PARAM_<type>,
 * NPR_CAMERA_CHOICES, NPR_POSE_*, NPR_FLIGHT_HEADER, NPR_SAVE_CHOICES),
 * which only harness/spec.c, where they become npr_harness_params, sees.
 *
 * A key added from now on is NPR_ATTR_LATE, and implies its default where
 * the default changes nothing older builds did, so that every cell that
 * leaves it alone keeps its spec text.
 */
#ifndef NPR_SPEC_KEYS_H
#define NPR_SPEC_KEYS_H

/* The attrs column's bits. */
typedef enum npr_key_attr {
    /* Added after runs were recorded: older builds do not know the key,
     * and behaved as if it held the implied value. Where a cell holds a
     * default that is the implied value, its spec text leaves the key out
     * (unless NPR_ATTR_WRITTEN), so that the cell keeps the spec text older
     * runs recorded (runs.csv's spec column, compare's cell matching, the
     * suite digest) and a spec without the key means its default; `nprbench
     * ab` leaves it out there too, so that older builds accept the spec. A
     * late key whose default is not the implied value is always written:
     * cells at that default render otherwise than the older runs did, and
     * must not pair with them in compare. */
    NPR_ATTR_LATE = 1 << 0,
    /* Changes nothing timed (what the capture pass keeps, how long a cell
     * may take, how ratios and repeat=auto read the times): compare
     * matches cells without it. */
    NPR_ATTR_UNTIMED = 1 << 1,
    /* Never in a cell's label: the variants, which a label starts with,
     * and keys that change nothing timed or drawn. */
    NPR_ATTR_HIDDEN = 1 << 2,
    /* A late key that the spec text names even at its implied default:
     * runs.csv files have named ratio_base=, target= and repeat_max= in
     * every cell since those keys were added (compare matches cells
     * without them, as they are untimed). */
    NPR_ATTR_WRITTEN = 1 << 3,
} npr_key_attr;

/* X(id, name, type, default, min, max, choices, attrs, implied, tol, help)
 *
 * attrs: npr_key_attr bits. implied and tol, for an NPR_ATTR_LATE key: the
 * value builds without the key behaved as if it held (text, read as the
 * key's type), and how far a number may lie from it and still count as
 * it; NULL and 0 for the other keys. */
#define NPR_HARNESS_KEYS(X)                                                  \
    X(MODEL, "model", STRING, "bunny", 0, 0, NULL, 0, NULL, 0,               \
      "a built-in model name or a mesh file path")                           \
    X(SHADE, "shade", STRING, "none", 0, 0, NULL, NPR_ATTR_HIDDEN, NULL, 0,  \
      "shading variant, or none")                                            \
    X(LINES, "lines", STRING, "none", 0, 0, NULL, NPR_ATTR_HIDDEN, NULL, 0,  \
      "line variant, or none; several joined by '+' are drawn in order")     \
    X(FACES, "faces", ENUM, "on", 0, 0, "on|off", NPR_ATTR_HIDDEN, NULL, 0,  \
      "off (with lines= and shade=none): the surface only hides lines, "     \
      "in a depth-only pass, as the 2004 x key; on with shade=none: lines "  \
      "with nothing hiding them")                                            \
    X(BACKEND, "backend", ENUM, "egl", 0, 0,                                 \
      "egl|egl-device|egl-surfaceless|osmesa", 0, NULL, 0,                   \
      "GL backend")                                                          \
    X(SIZE, "size", SIZE, "512x512", 1, 16384, NULL, 0, NULL, 0,             \
      "render target size in pixels")                                        \
    X(SAMPLES, "samples", INT, "0", 0, 64, NULL, 0, NULL, 0,                 \
      "MSAA samples (0: none)")                                              \
    X(FRAMES, "frames", INT, "300", 1, 10000000, NULL, 0, NULL, 0,           \
      "timed frames per repetition")                                         \
    X(WARMUP, "warmup", INT, "30", 0, 1000000, NULL, 0, NULL, 0,             \
      "untimed frames before each repetition")                               \
    X(REPEAT, "repeat", INT, "3", 1, 1000, "auto", 0, NULL, 0,               \
      "repetitions of the cell; auto: until the 95% interval of its median " \
      "frame time is within target= of it (at least 6, at most repeat_max=)") \
    X(TARGET, "target", FLOAT, "3", 0.1, 1000, NULL,                         \
      NPR_ATTR_LATE | NPR_ATTR_UNTIMED | NPR_ATTR_WRITTEN, "3", 0,           \
      "repeat=auto's goal: the interval's half-width, in percent of the "    \
      "median")                                                              \
    X(REPEAT_MAX, "repeat_max", INT, "30", 6, 1000, NULL,                    \
      NPR_ATTR_LATE | NPR_ATTR_UNTIMED | NPR_ATTR_WRITTEN, "30", 0,          \
      "repeat=auto's cap on repetitions")                                    \
    X(RATIO_BASE, "ratio_base", STRING, "auto", 0, 0, NULL,                  \
      NPR_ATTR_LATE | NPR_ATTR_UNTIMED | NPR_ATTR_WRITTEN, "auto", 0,        \
      "the variant this cell's speed ratio is taken against, in a cell of "  \
      "the same model and size (auto: its family's base, which `nprbench "   \
      "list families` shows, or for line variants of several families its "  \
      "shade= without lines; full: its own variant at lod=1)")               \
    X(CAMERA, "camera", ENUM, "orbit", 0, 0, NPR_CAMERA_CHOICES, 0, NULL, 0, \
      "camera path: static holds the pose azimuth=, elevation= and "         \
      "distance= give; flight replays flight='s poses, one a frame")         \
    X(AZIMUTH, "azimuth", FLOAT, "30", -NPR_POSE_AZIMUTH_MAX,                \
      NPR_POSE_AZIMUTH_MAX, NULL, NPR_ATTR_LATE, "30", 0,                    \
      "camera=static's eye: degrees about +y, measured from +z")             \
    X(ELEVATION, "elevation", FLOAT, "10", -NPR_POSE_ELEVATION_MAX,          \
      NPR_POSE_ELEVATION_MAX, NULL, NPR_ATTR_LATE, "10", 0,                  \
      "camera=static's eye: degrees above the xz plane")                     \
    X(DISTANCE, "distance", FLOAT, "3", NPR_POSE_DISTANCE_MIN,               \
      NPR_POSE_DISTANCE_MAX, NULL, NPR_ATTR_LATE, "3", 0,                    \
      "camera=static's eye: distance from the model's centre in model "      \
      "units (the model fills the unit sphere)")                             \
    X(FLIGHT, "flight", STRING, "", 0, 0, NULL, NPR_ATTR_LATE, "", 0,        \
      "camera=flight's file (none by default; a path without ':' or "        \
      "','): '"                                                              \
      NPR_FLIGHT_HEADER "', then one 'AZIMUTH ELEVATION DISTANCE' line a "   \
      "frame; frames past its last pose wrap round to its first")            \
    X(PROJECTION, "projection", ENUM, "perspective", 0, 0,                   \
      "perspective|ortho", 0, NULL, 0,                                       \
      "camera projection (ortho: the same view height "                      \
      "at the origin as perspective's 45 degrees)")                          \
    X(NEAR, "near", FLOAT, "0", 0, 1e9, NULL, 0, NULL, 0,                    \
      "near plane's distance from the eye, in model units (the model fills " \
      "the unit sphere; 0: automatic, the path's distance - 1.05)")          \
    X(FAR, "far", FLOAT, "0", 0, 1e9, NULL, 0, NULL, 0,                      \
      "far plane's distance from the eye, in model units (0: automatic, "    \
      "distance + 1.05); must exceed near= when both are set; a 24-bit "     \
      "depth buffer too coarse for the pair is reported in `warning`")       \
    X(SPEED, "speed", FLOAT, "1", -360, 360, NULL, 0, NULL, 0,               \
      "camera path rate (1: one degree of orbit per frame; static and "      \
      "flight do not move by it)")                                           \
    X(LIGHT, "light", ENUM, "camera", 0, 0, "camera|world|object",           \
      0, NULL, 0,                                                            \
      "frame the light is fixed in (world and object coincide: the model "   \
      "does not move in the world)")                                         \
    X(LIGHT_AZIMUTH, "light_azimuth", FLOAT, "-75", -3600, 3600, NULL,       \
      NPR_ATTR_LATE, "-16.70", 0.01,                                         \
      "the light's direction in light='s frame: degrees about its up axis "  \
      "from its +z (towards the viewer for light=camera), negative to the "  \
      "left; the default lights from well to the left, so that "             \
      "cool-to-warm shading shows both its ends")                            \
    X(LIGHT_ELEVATION, "light_elevation", FLOAT, "30", -90, 90, NULL,        \
      NPR_ATTR_LATE, "25.59", 0.01,                                          \
      "the light's degrees above the horizontal plane of light='s frame")    \
    X(SEED, "seed", INT, "1", 0, 4294967295.0, NULL, 0, NULL, 0,             \
      "seed of every random choice")                                         \
    X(SYNC, "sync", ENUM, "finish", 0, 0, "finish|fence", 0, NULL, 0,        \
      "how a frame's end is waited for: glFinish or a fence")                \
    X(OPT, "opt", ENUM, "cache", 0, 0,                                       \
      "cache|none|overdraw|packed|packed16", 0, NULL, 0,                     \
      "the mesh as the GPU gets it: cache: meshoptimizer's vertex-cache "    \
      "and fetch order; none: the file's order; overdraw: the cache order "  \
      "then meshoptimizer's overdraw order; packed: the cache order with "   \
      "normals as 10-bit signed integers (16 bytes a vertex, not 24); "      \
      "packed16: as packed, positions as 16-bit signed normalised integers " \
      "too (12 bytes)")                                                      \
    X(LOD, "lod", FLOAT, "1", 0.0001, 1, "auto|path", 0, NULL, 0,            \
      "level of detail: a target fraction of the triangles "                 \
      "(meshopt_simplify); auto: the coarsest level whose error projects "   \
      "to at most lod_px= pixels where the path comes closest; path: a "     \
      "level chosen each frame by the same rule at its distance")            \
    X(LOD_PX, "lod_px", FLOAT, "0.5", 0.001, 1000, NULL,                     \
      NPR_ATTR_LATE, "0.5", 0,                                               \
      "lod=auto and lod=path's tolerance: the most pixels a level's "        \
      "geometric error may span on screen")                                  \
    X(DURATION, "duration", FLOAT, "0", 0, 86400, NULL, 0, NULL, 0,          \
      "seconds of timed frames per repetition instead of frames= (0: off)")  \
    X(CAPTURES, "captures", INT, "32", 0, 100000, NULL, 0, NULL, 0,          \
      "frames replayed untimed for the stability and accuracy metrics")      \
    X(CAPTURE_STRIDE, "capture_stride", INT, "1", 1, 10000, NULL,            \
      0, NULL, 0,                                                            \
      "path frames between captures")                                        \
    X(SAVE, "save", ENUM, "first", 0, 0, NPR_SAVE_CHOICES,                   \
      NPR_ATTR_UNTIMED | NPR_ATTR_HIDDEN, NULL, 0,                           \
      "captured frames kept in RUN_DIR/frames/cell-NNN/: capture-0000.png "  \
      "only (first, for a report's contact sheet), none, every capture as "  \
      "PNG (frames), or also each one's depth and position as EXR (all)")    \
    X(REF, "ref", ENUM, "off", 0, 0, "off|on|analytic", 0, NULL, 0,          \
      "compare with the family's reference: at 4x4 supersampling, or for "   \
      "pencil the target tone (tone_err); analytic also scores suggestive "  \
      "contours against the closed-form truth (models with a closed form)")  \
    X(LINE_TOL_PX, "line_tol_px", INT, "1", 0, 16, NULL,                     \
      NPR_ATTR_LATE | NPR_ATTR_UNTIMED, "1", 0,                              \
      "line accuracy on pixels: a line pixel counts when one of the other "  \
      "side lies within this many pixels (the square neighbourhood)")        \
    X(LINE_REF, "line_ref", STRING, "family", 0, 0, NULL,                    \
      NPR_ATTR_LATE | NPR_ATTR_UNTIMED, "family", 0,                         \
      "what line accuracy is taken against: family (each line variant's "    \
      "family reference, or with ref=analytic its truth) or one lines= "     \
      "variant for every line variant of the cell (silhouette.exact, say, "  \
      "to check that apparent ridges on a sphere are its contour)")          \
    X(CELL_TIMEOUT, "cell_timeout", FLOAT, "120", 1, 86400, NULL,            \
      NPR_ATTR_UNTIMED | NPR_ATTR_HIDDEN, NULL, 0,                           \
      "seconds a cell's process may take before it is stopped")              \
    X(SPLIT, "split", INT, "8", 1, 64, NULL, 0, NULL, 0,                     \
      "draw the mesh in N parts with a glFlush between (llvmpipe overlaps "  \
      "rasterizing a part with transforming the next)")

#endif
