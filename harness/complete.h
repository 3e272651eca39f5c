/*
 * Words for the shell's completion (harness/nprbench.bash, installed as
 * share/bash-completion/completions/nprbench): the hidden command
 * `nprbench list --complete WHAT [WORD]` prints one candidate a line,
 * each beginning with WORD, taken from the tables `nprbench list` prints
 * (the harness keys, the variant registry, the model sets, the suites
 * folder), so that completion offers what this very binary takes.
 *
 *   commands    the commands (npr_cli_main's, and app/main.c's view)
 *   topics      list's topics, and --all
 *   help        help's topics: the commands and paths
 *   suites      the suite names in npr_suites_dir()
 *   spec        ways to go on with WORD, a spec being typed: keys (the
 *               harness's, set, and the parameters of the variants the
 *               spec names so far), and values: variant names for shade=
 *               and lines= (after ',' and, in lines=, '+'), model names,
 *               model sets, a key's choices and its default
 *
 * Candidates are whole words (model=bunny:shade=gooch.vertex), not the
 * part after the shell's last word break: the script cuts that off.
 */
#ifndef NPR_COMPLETE_H
#define NPR_COMPLETE_H

/* argv: WHAT [WORD] (what follows `list --complete`). Returns an exit
 * status: 0, or 2 for an unknown WHAT. */
int npr_complete_main(int argc, char **argv);

#endif
