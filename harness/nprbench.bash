# bash completion for nprbench: installed as
# share/bash-completion/completions/nprbench (CMakeLists.txt); from a
# clone, `source harness/nprbench.bash`.
#
# The words come from the binary being completed, through its hidden
# `nprbench list --complete WHAT [WORD]` (harness/complete.h): commands,
# list's and help's topics, suites, and in specs (-b, view) the keys, the
# variants, the models, the model sets and each key's values, from the
# same tables `nprbench list` prints. Options come from the command's own
# --help. So a build with other variants completes its own.

# The part of a word readline replaces: what follows its last word break
# character (COMP_WORDBREAKS holds '=' and ':' by default, so in
# shade=gooch.vertex only "gooch.vertex" is replaced).
_nprbench_reply()
{
    local cur=$1 wb=${COMP_WORDBREAKS-$' \t\n"\'><=;|&(:'} c
    shift
    local keep=${cur##*["$wb"]}
    local drop=${cur%"$keep"}
    COMPREPLY=()
    for c in "$@"; do
        [[ $c == "$cur"* ]] && COMPREPLY+=("${c#"$drop"}")
    done
    return 0
}

_nprbench()
{
    # Whole words split at white space only, from the line up to the
    # cursor: bash's own COMP_WORDS splits at '=' and ':' too, which a
    # spec is full of.
    local line=${COMP_LINE:0:COMP_POINT}
    local cur=${line##*[[:space:]]}
    local -a words cands
    read -r -a words <<< "${line:0:${#line}-${#cur}}"
    local bin=${words[0]:-nprbench} cmd=${words[1]-} prev=
    (( ${#words[@]} )) && prev=${words[${#words[@]}-1]}
    bin=${bin/#\~/$HOME}

    if (( ${#words[@]} <= 1 )); then
        mapfile -t cands < <("$bin" list --complete commands 2>/dev/null)
        _nprbench_reply "$cur" "${cands[@]}"
        return 0
    fi
    if [[ $cur == -* ]]; then
        # the options as the command's --help lists them, first column
        mapfile -t cands < <("$bin" "$cmd" --help 2>/dev/null |
            sed -n 's/^  *\(-[^ ].*\)/\1/p' | sed 's/  .*//' |
            grep -oE -- '--?[a-zA-Z][-a-zA-Z]*')
        _nprbench_reply "$cur" "${cands[@]}"
        return 0
    fi
    case $cmd:$prev in
    *:--out | *:--resume | *:--script | *:--times | compare:* | merge:* | \
    report:*)
        mapfile -t COMPREPLY < <(compgen -f -- "$cur")
        compopt -o filenames 2>/dev/null
        return 0
        ;;
    view:--size | view:--frames | view:--warmup | *:--pairs | *:--seed | \
    *:--noise | *:--shard | *:--interleave-seed)
        return 0 # a number
        ;;
    run:-b | run:--bench | ab:-b | ab:--bench | view:*)
        mapfile -t cands < <("$bin" list --complete spec "$cur" 2>/dev/null)
        _nprbench_reply "$cur" "${cands[@]}"
        compopt -o nospace 2>/dev/null # a spec goes on with ':'
        return 0
        ;;
    run:--backend)
        mapfile -t cands < <("$bin" list --complete spec "backend=$cur" \
            2>/dev/null | sed 's/^backend=//')
        _nprbench_reply "$cur" "${cands[@]}"
        return 0
        ;;
    list:*)
        mapfile -t cands < <("$bin" list --complete topics 2>/dev/null)
        _nprbench_reply "$cur" "${cands[@]}"
        return 0
        ;;
    help:*)
        mapfile -t cands < <("$bin" list --complete help 2>/dev/null)
        _nprbench_reply "$cur" "${cands[@]}"
        return 0
        ;;
    run:* | ab:*)
        # a suite by name, or a suite file (ab's builds are files too)
        mapfile -t cands < <("$bin" list --complete suites 2>/dev/null)
        _nprbench_reply "$cur" "${cands[@]}"
        local f
        while IFS= read -r f; do COMPREPLY+=("$f"); done \
            < <(compgen -f -- "$cur")
        compopt -o filenames 2>/dev/null
        return 0
        ;;
    esac
    return 0
}

complete -F _nprbench nprbench
