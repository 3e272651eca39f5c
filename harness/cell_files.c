#include "cell_files.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <xxhash.h>

int npr_file_xxh3(const char *path, char out[17])
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    XXH3_state_t *s = XXH3_createState();
    if (!s) {
        fclose(f);
        return -1;
    }
    XXH3_64bits_reset(s);
    char buf[65536];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0)
        XXH3_64bits_update(s, buf, got);
    int bad = ferror(f);
    fclose(f);
    unsigned long long h = XXH3_64bits_digest(s);
    XXH3_freeState(s);
    if (bad)
        return -1;
    snprintf(out, 17, "%016llx", h);
    return 0;
}

void npr_cell_files_free(npr_env_file *files, size_t count)
{
    for (size_t i = 0; files && i < count; i++) {
        free((char *)files[i].hash);
        free((char *)files[i].path);
    }
    free(files);
}

long npr_cell_files(const npr_cell_list *cells, const int *numbers,
                    npr_env_file **out)
{
    size_t n = 0, cap = 0;
    npr_env_file *files = NULL;
    *out = NULL;
    for (size_t i = 0; i < cells->count; i++) {
        const npr_cell *c = &cells->cells[i];
        for (int s = 0; s < npr_cell_slot_count(c); s++) {
            const npr_variant *v = c->variant[s];
            for (int k = 0; v && v->params && v->params[k].name; k++) {
                const char *path = c->params[s][k].text;
                if (v->params[k].type != NPR_PARAM_PATH || !path[0])
                    continue;
                if (n == cap) {
                    cap = cap ? 2 * cap : 8;
                    npr_env_file *t = realloc(files, cap * sizeof *t);
                    if (!t) {
                        npr_cell_files_free(files, n);
                        return -1;
                    }
                    files = t;
                }
                char hash[17];
                npr_env_file *e = &files[n];
                e->cell = numbers ? numbers[i] : (long)i + 1;
                e->key = v->params[k].name; /* static */
                e->path = strdup(path);
                e->hash = npr_file_xxh3(path, hash) == 0 ? strdup(hash)
                                                          : NULL;
                if (!e->path) {
                    free((char *)e->hash);
                    npr_cell_files_free(files, n);
                    return -1;
                }
                n++;
            }
        }
    }
    *out = files;
    return (long)n;
}
