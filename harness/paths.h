/*
 * Where nprbench finds its suites and puts its runs, so that the same
 * binary works from its build tree and installed (`cmake --install`, the
 * .deb), wherever the install tree is moved and whether or not the source
 * tree still exists.
 *
 * A binary is "of the build tree" when its real path (/proc/self/exe)
 * lies under the build directory it was compiled in: build/nprbench and
 * build/tests/test_*. Such a binary reads the source tree it was built
 * from, as before installing existed. Any other is an installed one: it
 * finds its data beside itself, BINDIR/../share/nprbench (the relative
 * path between the install's bin and data folders, compiled in), and
 * never looks at the source tree.
 *
 * The strings are computed on first use and live as long as the process.
 */
#ifndef NPR_PATHS_H
#define NPR_PATHS_H

/* The folder of named suites (`nprbench run default`):
 *   $NPR_SUITES_DIR, when set and not empty;
 *   else, for a build-tree binary, the source tree's harness/suites;
 *   else share/nprbench/suites of the binary's own install tree. */
const char *npr_suites_dir(void);

/* Where `nprbench run` makes its run directories without --out: the
 * source tree's results/runs for a build-tree binary (git-ignored, where
 * the README's commands look), results/runs under the current directory
 * for an installed one (a run is the user's data: it goes where they
 * work, not into a prefix that is shared and often read-only). */
const char *npr_runs_dir(void);

/* 1 for a binary of the build tree, 0 for an installed one. */
int npr_build_tree(void);

/* The binary's real path, or "" when /proc/self/exe cannot be read. */
const char *npr_self_path(void);

#endif
