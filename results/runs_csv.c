#include "runs_csv.h"

#include <stdio.h>

#include "csv.h"

const char *const npr_runs_column_names[] = {
#define NPR_RUNS_NAME(name) #name,
    NPR_RUNS_COLUMNS(NPR_RUNS_NAME)
#undef NPR_RUNS_NAME
};

int npr_runs_csv_header(FILE *f)
{
    return npr_csv_write_row(f, npr_runs_column_names, NPR_RUNS_COLUMN_COUNT);
}
