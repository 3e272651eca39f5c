/*
 * libFuzzer target: the bytes as suite text (npr_suite_parse), and their
 * first line as one spec (npr_spec_expand). Nothing touches the disk: a
 * suite's model= is a name or path that expansion never opens.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "spec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    npr_cell_list l = {0};
    char err[2048];
    npr_suite_parse((const char *)data, size, "fuzz", NULL, &l, err,
                    sizeof err);
    npr_cell_list_free(&l);

    const uint8_t *nl = memchr(data, '\n', size);
    size_t n = nl ? (size_t)(nl - data) : size;
    char *line = malloc(n + 1);
    if (!line)
        return 0;
    memcpy(line, data, n);
    line[n] = '\0';
    npr_spec_expand(line, NULL, "fuzz", &l, err, sizeof err);
    npr_cell_list_free(&l);
    free(line);
    return 0;
}
