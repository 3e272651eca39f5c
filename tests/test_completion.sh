#!/usr/bin/env bash
# bash's completion of nprbench (harness/nprbench.bash; CTest:
# completion). With the script sourced, bash's completion variables set
# as bash sets them for a TAB at the end of a line that begins with the
# binary under test, and _nprbench called, COMPREPLY holds:
# - after `run -b shade=`: exactly the shading variants `nprbench list
#   variants` shows, and none; after `lines=`, the line variants and
#   none; after `lines=silhouette.cached+`, the line variants;
# - after `run -b set=`: exactly the model sets `nprbench list` shows;
#   after `model=`, exactly its models;
# - after `run -b model=bunny:shade=gooch.vertex:`: the harness keys
#   `list keys` shows and gooch.vertex's own parameters as `list
#   variants` shows them, each with its '=' (nothing already set);
# - a key's choices: `faces=` gives on and off;
# - after `nprbench `: the commands, each of which nprbench takes; after
#   `list `: list's topics, each of which it takes;
# - after `run `: every suite `list suites` lists; after `run --s`: run's
#   options that begin so, as run --help lists them.
#
# usage: test_completion.sh NPRBENCH COMPLETION_SCRIPT
set -euo pipefail
bin=$1
# shellcheck source=../harness/nprbench.bash
source "$2"
tmp=$(mktemp -d /tmp/nprbench-completion.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
failed=0
fail() {
    echo "test_completion: $*" >&2
    failed=1
}

# COMPREPLY for the line "$bin $1" with the cursor at its end, one a line,
# sorted. Bash splits COMP_WORDS at COMP_WORDBREAKS too; the function
# reads COMP_LINE and COMP_POINT, which bash sets as here.
complete_line() {
    COMP_WORDBREAKS=$' \t\n"\'><=;|&(:'
    COMP_LINE="$bin $1"
    COMP_POINT=${#COMP_LINE}
    local split
    split=$(sed 's/\([=:]\)/ \1 /g' <<<"$COMP_LINE")
    read -r -a COMP_WORDS <<<"$split"
    [[ $COMP_LINE == *[[:space:]=:] ]] && COMP_WORDS+=("")
    COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
    COMPREPLY=()
    _nprbench "$bin" "${COMP_WORDS[COMP_CWORD]}" \
        "${COMP_WORDS[COMP_CWORD - 1]}"
    printf '%s\n' "${COMPREPLY[@]}" | sed '/^$/d' | sort -u
}

# expect WHAT GOT WANT: the two sorted lists are the same
expect() {
    if [ "$2" != "$3" ]; then
        fail "$1: offered"
        diff <(echo "$3") <(echo "$2") | sed 's/^/    /' >&2 || true
    fi
}

"$bin" list variants >"$tmp/variants"
"$bin" list >"$tmp/all"
# the variants of one kind, as list shows them
variants() {
    awk -v kind="$1" '/^[a-z]/ { on = index($0, "(" kind "=) variants:") > 0 }
        on && /^  [^ ]+: / { sub(/^  /, ""); sub(/: .*/, ""); print }' \
        "$tmp/variants" | sort -u
}
shade=$(variants shade)
lines=$(variants lines)
[ -n "$shade" ] && [ -n "$lines" ] || fail "list variants shows none"

expect "run -b shade=" "$(complete_line 'run -b shade=')" \
    "$(printf '%s\nnone\n' "$shade" | sort -u)"
expect "run -b shade=go" "$(complete_line 'run -b shade=go')" \
    "$(grep '^go' <<<"$shade")"
expect "run -b lines=" "$(complete_line 'run -b lines=')" \
    "$(printf '%s\nnone\n' "$lines" | sort -u)"
expect "run -b model=cube:lines=silhouette.cached+" \
    "$(complete_line 'run -b model=cube:lines=silhouette.cached+')" \
    "$(sed 's/^/silhouette.cached+/' <<<"$lines" | sort -u)"

# the model sets (lines "NAME: about" under "model sets") and models
sets=$(awk '/^model sets/ { on = 1; next } /^in no set/ { on = 0 }
    on && /^[^ ]+: / { sub(/: .*/, ""); print }' "$tmp/all" | sort -u)
models=$(awk '/^model sets/ { on = 1; next } /^$/ { on = 0 }
    on && /^  [^ ]/ { print $1 }' "$tmp/all" | sort -u)
[ -n "$sets" ] && [ -n "$models" ] || fail "list shows no model sets"
expect "run -b set=" "$(complete_line 'run -b set=')" "$sets"
expect "run -b model=" "$(complete_line 'run -b model=')" "$models"

# keys: the harness's (list keys: "  NAME  ...", set last) and
# gooch.vertex's parameters ("    NAME ..." under "  gooch.vertex: ")
keys=$("$bin" list keys | awk '/^  [a-z_]+ / { print $1 }')
params=$(awk '/^  [^ ]+: / { on = index($0, "  gooch.vertex: ") == 1; next }
    on && /^    [a-z_]+ / { print $1 }' "$tmp/variants")
[ -n "$params" ] || fail "list variants shows no parameter of gooch.vertex"
want=$(printf '%s\n%s\n' "$keys" "$params" | grep -vx 'model\|shade' |
    sed 's/$/=/' | sort -u)
expect "run -b model=bunny:shade=gooch.vertex:" \
    "$(complete_line 'run -b model=bunny:shade=gooch.vertex:')" "$want"
expect "run -b faces=" "$(complete_line 'run -b faces=')" "$(printf 'off\non')"

# commands and topics, each taken by nprbench
cmds=$(complete_line '')
for c in run list compare ab merge report view help version; do
    grep -qx "$c" <<<"$cmds" || fail "'nprbench ' does not offer $c"
done
for c in $cmds; do
    if "$bin" help "$c" 2>&1 | grep -q "unknown command"; then
        fail "'nprbench ' offers $c, which is no command"
    fi
done
topics=$(complete_line 'list ')
for t in $topics; do
    [ "$t" = models ] && continue # loads every model: list's own test
    "$bin" list "$t" >/dev/null 2>"$tmp/err" ||
        fail "'list ' offers $t, which list refuses: $(cat "$tmp/err")"
done
grep -qx models <<<"$topics" || fail "'list ' does not offer models"

# suites (run also completes file names: those of this empty folder)
suites=$("$bin" list suites | awk 'NR > 1 { print $1 }' | sort -u)
[ -n "$suites" ] || fail "list suites lists none"
expect "run " "$(cd "$tmp" && mkdir -p empty && cd empty &&
    complete_line 'run ')" "$suites"
expect "run --s" "$(complete_line 'run --s')" \
    "$(printf -- '--sequential\n--shard\n')"

[ $failed -eq 0 ] && echo "test_completion: ok"
exit $failed
