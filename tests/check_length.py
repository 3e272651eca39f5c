#!/usr/bin/env python3
"""Short functions and files (issue 17): every .c, .h and .cpp file of the
program's sources (algorithms/, harness/, variants/, results/: all but
tests/ and fuzz/) has at most 900 lines, and no function defined at
column 0 is longer than 150 lines from the first line of its signature
to its closing brace at column 0.

usage: check_length.py [REPO_ROOT]   (default: the folder above tests/)

Prints each offender as FILE:LINE: NAME: N lines, and exits 1 when there
is one, 0 when there is none. There are no exceptions: split what is too
long.

A function is found the way this code base writes one: a line at column 0
that starts a declaration (not a comment, a preprocessor line, a brace or
white space), then, before any ';', a parameter list and an opening brace
(at the end of a signature line or alone at column 0), with no '=' outside
parentheses (an initialised table is no function). It ends at the first
line after its opening brace that starts with '}' (or on the same line,
when it opens and closes there). Comments and string and character
literals are blanked first, so braces, semicolons and parentheses in them
count for nothing.
"""
import os
import re
import sys

MAX_FILE_LINES = 900
MAX_FUNCTION_LINES = 150
SOURCE_DIRS = ("algorithms", "harness", "variants", "results")
EXTENSIONS = (".c", ".h", ".cpp")


def blank_comments_and_literals(text):
    """text with comments and the insides of string and character
    literals replaced by spaces; newlines are kept, so lines keep their
    numbers and their first column."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "/" and text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + re.sub(r"[^\n]", " ", text[i + 1:j - 1]) + c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def starts_declaration(line):
    return bool(line) and (line[0].isalpha() or line[0] == "_")


def outside_parens(s):
    """s without what lies inside parentheses."""
    depth, kept = 0, []
    for ch in s:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif depth == 0:
            kept.append(ch)
    return "".join(kept)


def function_name(signature):
    """The name before the first parameter list that is not an
    attribute's."""
    depth = 0
    for m in re.finditer(r"[()]", signature):
        if m.group() == ")":
            depth -= 1
            continue
        if depth == 0:
            before = re.search(r"([A-Za-z_][\w:~]*)\s*$", signature[:m.start()])
            name = before.group(1) if before else "?"
            if name not in ("__attribute__", "__declspec", "alignas"):
                return name
        depth += 1
    return "?"


def functions(lines):
    """(first line, name, length) of each function defined in lines (as
    blanked), lines numbered from 1."""
    found = []
    i, n = 0, len(lines)
    while i < n:
        if not starts_declaration(lines[i]):
            i += 1
            continue
        # the signature: up to its '{', or not a function at a ';' or at
        # another line at column 0
        j, sig, open_at = i, "", None
        while j < n:
            line = lines[j]
            if (j > i and line.strip() and not line[0].isspace()
                    and line[0] != "{"):
                break
            brace = line.find("{")
            semi = line.find(";")
            if semi >= 0 and (brace < 0 or semi < brace):
                break
            if brace >= 0:
                sig += " " + line[:brace]
                open_at = j
                break
            sig += " " + line
            j += 1
        if open_at is None or "(" not in sig or "=" in outside_parens(sig):
            i += 1
            continue
        rest = lines[open_at][lines[open_at].find("{"):]
        if rest.count("{") <= rest.count("}"):
            end = open_at  # opened and closed on one line
        else:
            end = open_at + 1
            while end < n and not lines[end].startswith("}"):
                end += 1
            end = min(end, n - 1)
        found.append((i + 1, function_name(sig), end - i + 1))
        i = end + 1
    return found


def source_files(root):
    for top in SOURCE_DIRS:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs.sort()
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    yield os.path.join(folder, name)


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.dirname(
        os.path.dirname(os.path.abspath(__file__)))
    offenders = 0
    for path in source_files(root):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        rel = os.path.relpath(path, root)
        lines = text.splitlines()
        if len(lines) > MAX_FILE_LINES:
            print(f"{rel}:1: file: {len(lines)} lines "
                  f"(at most {MAX_FILE_LINES})")
            offenders += 1
        for line, name, length in functions(
                blank_comments_and_literals(text).splitlines()):
            if length > MAX_FUNCTION_LINES:
                print(f"{rel}:{line}: {name}: {length} lines "
                      f"(at most {MAX_FUNCTION_LINES})")
                offenders += 1
    if offenders:
        print(f"check_length: {offenders} over the limits")
        return 1
    print("check_length: every file and function within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
