#include "labels.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spec_text.h"

void npr_label_variants(const char *shade, const char *lines,
                        const char *faces, char *out, size_t n)
{
    int has_lines = lines[0] && strcmp(lines, "none") != 0;
    int off = strcmp(faces, "off") == 0;
    if (has_lines && strcmp(shade, "none") == 0)
        snprintf(out, n, "%s%s", lines, off ? " faces=off" : "");
    else if (has_lines) /* not '+', which joins line variants in lines= */
        snprintf(out, n, "%s" NPR_LABEL_JOIN "%s", shade, lines);
    else
        snprintf(out, n, "%s%s", shade, off ? " faces=off" : "");
}

static void variants_of_spec(const char *spec, char *out, size_t n)
{
    char shade[128], lines[128], faces[16];
    npr_spec_value(spec, "shade", shade, sizeof shade);
    npr_spec_value(spec, "lines", lines, sizeof lines);
    npr_spec_value(spec, "faces", faces, sizeof faces);
    npr_label_variants(shade[0] ? shade : "none", lines, faces, out, n);
}

/* Whether a label may show key: not a hidden key (NPR_ATTR_HIDDEN,
 * spec_keys.h), nor model= unless show_model. */
static int label_key(const char *key, int show_model)
{
    const npr_spec_key *k = npr_spec_key_find(key);
    if (k && (k->attrs & NPR_ATTR_HIDDEN))
        return 0;
    return show_model || strcmp(key, "model") != 0;
}

void npr_label_cells(const char *const *specs, size_t n, int show_model,
                     char (*out)[NPR_LABEL_LEN])
{
    /* each cell's variants once: a cell's labels compare it with the
     * cells of the same variants */
    char(*var)[NPR_LABEL_LEN] = malloc((n ? n : 1) * sizeof *var);
    if (!var) {
        for (size_t j = 0; j < n; j++)
            variants_of_spec(specs[j], out[j], NPR_LABEL_LEN);
        return;
    }
    for (size_t j = 0; j < n; j++)
        variants_of_spec(specs[j], var[j], NPR_LABEL_LEN);
    for (size_t j = 0; j < n; j++) {
        const char *vi = var[j];
        int o = snprintf(out[j], NPR_LABEL_LEN, "%s", vi);
        for (const char *p = specs[j]; *p && o < NPR_LABEL_LEN - 1;) {
            size_t len = strcspn(p, ":"), klen = strcspn(p, "=");
            char key[64], val[256];
            snprintf(key, sizeof key, "%.*s", (int)(klen < len ? klen : len),
                     p);
            snprintf(val, sizeof val, "%.*s",
                     klen < len ? (int)(len - klen - 1) : 0, p + klen + 1);
            int show = label_key(key, show_model), differs = 0;
            for (size_t k = 0; show && !differs && k < n; k++) {
                char other[256];
                if (k == j || strcmp(var[k], vi) != 0)
                    continue;
                npr_spec_value(specs[k], key, other, sizeof other);
                differs = strcmp(other, val) != 0;
            }
            if (differs)
                o += snprintf(out[j] + o, NPR_LABEL_LEN - (size_t)o, " %.*s",
                              (int)len, p);
            p += len;
            if (*p == ':')
                p++;
        }
    }
    free(var);
}
