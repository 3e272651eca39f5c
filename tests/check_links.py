#!/usr/bin/env python3
"""The documentation's links lead somewhere, and the README stays short.

usage: check_links.py [REPO_ROOT]   (default: the folder above tests/)
       check_links.py --self-test

Every Markdown file of the tree (README.md, docs/, results/README.md,
fuzz/README.md and any other *.md outside build trees and dot folders)
is read for its links: inline links and images, [text](target) and
![alt](target), and reference definitions, [label]: target, outside
fenced code and code spans. A target with a scheme (https:, mailto:) is
left alone. Any other must name a file or folder that exists, relative to
the file that links it; a #anchor must be the anchor of one of the
target's headings (or of the file's own, for a bare #anchor), as GitHub
makes them: lower case, punctuation but '-' and '_' dropped, spaces to
'-', and -1, -2 ... after a repeated one. README.md must have at most
MAX_README_LINES lines (issue 31: a README a newcomer reads in ten
minutes; the details live in docs/), and its test command (the line of
its code that starts `harness/setup.sh && ctest`) must be a line of
.ci/run, which CI runs as the README gives it.

Prints each broken link as FILE:LINE: TARGET: why, and exits 1 when there
is one or the README is too long, 0 otherwise.
"""
import os
import re
import sys
import tempfile

MAX_README_LINES = 260

INLINE = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]*)>?"
                    r"(?:\s+\"[^\"]*\")?\s*\)")
REFDEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+\".*\")?\s*$")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")


def markdown_files(root):
    """The tree's *.md files, skipping dot folders and build trees (a
    folder holding CMakeCache.txt or named build*)."""
    found = []
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs
                         if not x.startswith(".") and not x.startswith("build")
                         and not os.path.exists(
                             os.path.join(d, x, "CMakeCache.txt")))
        found += [os.path.join(d, f) for f in sorted(files)
                  if f.endswith(".md")]
    return found


def outside_fences(text):
    """(line number, line) for the lines outside fenced code."""
    fence = None
    for n, line in enumerate(text.split("\n"), 1):
        m = re.match(r"^\s{0,3}(`{3,}|~{3,})", line)
        if m and fence is None:
            fence = m.group(1)
            continue
        if m and line.strip().startswith(fence):
            fence = None
            continue
        if fence is None:
            yield n, line


def prose_lines(text):
    """The lines outside fenced code with code spans blanked, so that a
    link written as an example is no link."""
    for n, line in outside_fences(text):
        yield n, re.sub(r"(`+)(?:(?!\1).)+?\1",
                        lambda c: " " * len(c.group(0)), line)


def slug(heading):
    """GitHub's anchor for a heading's text."""
    h = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links: their text
    h = re.sub(r"<[^>]+>", "", h).strip().lower()
    h = re.sub(r"[^\w\- ]", "", h)
    return h.replace(" ", "-")


def anchors(path, cache={}):
    """The anchors of a Markdown file's headings."""
    if path not in cache:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        seen, out = {}, set()
        for _, line in outside_fences(text):  # headings keep code spans' text
            m = HEADING.match(line)
            if not m:
                continue
            s = slug(m.group(2))
            k = seen.get(s, 0)
            seen[s] = k + 1
            out.add(s if k == 0 else "%s-%d" % (s, k))
        cache[path] = out
    return cache[path]


def check_file(path, root):
    """The broken links of one file, as messages."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    rel = os.path.relpath(path, root)
    bad = []
    for n, line in prose_lines(text):
        targets = [m.group(1) for m in INLINE.finditer(line)]
        m = REFDEF.match(line)
        if m:
            targets.append(m.group(1))
        for t in targets:
            if not t or SCHEME.match(t):
                continue
            file_part, _, anchor = t.partition("#")
            dest = (os.path.normpath(os.path.join(os.path.dirname(path),
                                                  file_part))
                    if file_part else path)
            why = None
            if not os.path.exists(dest):
                why = "no such file"
            elif anchor:
                if not dest.endswith(".md") or os.path.isdir(dest):
                    why = "an anchor into a file that is not Markdown"
                elif anchor not in anchors(dest):
                    why = "no heading with anchor #%s in %s" % (
                        anchor, os.path.relpath(dest, root))
            if why:
                bad.append("%s:%d: %s: %s" % (rel, n, t, why))
    return bad


def check(root):
    """Every message about the tree at root: broken links, a long README."""
    bad = []
    for path in markdown_files(root):
        bad += check_file(path, root)
    readme = os.path.join(root, "README.md")
    if os.path.exists(readme):
        with open(readme, encoding="utf-8") as f:
            n = f.read().count("\n")
        if n > MAX_README_LINES:
            bad.append("README.md: %d lines, more than %d: move the detail "
                       "into docs/" % (n, MAX_README_LINES))
        bad += check_ci(root, readme)
    return bad


def check_ci(root, readme):
    """The README's test command is one of .ci/run's lines."""
    ci = os.path.join(root, ".ci", "run")
    if not os.path.exists(ci):
        return []
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    fenced = set(text.split("\n")) - set(l for _, l in outside_fences(text))
    cmds = [l for l in fenced if l.startswith("harness/setup.sh && ctest")]
    if not cmds:
        return ["README.md: no test command (a line `harness/setup.sh && "
                "ctest ...` in a code block)"]
    with open(ci, encoding="utf-8") as f:
        ci_lines = set(l.strip() for l in f.read().split("\n"))
    return ["README.md: its test command `%s` is not a line of .ci/run"
            % c for c in sorted(cmds) if c not in ci_lines]


def self_test():
    """The checker finds each kind of broken link in a small tree and
    passes the good ones."""
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        os.makedirs(os.path.join(root, "build", "x"))
        os.makedirs(os.path.join(root, ".ci"))
        files = {
            "README.md": "# Top\n\n"
                         "[ok](docs/a.md) [ok](docs/a.md#the-mesh-opt)\n"
                         "![img](docs/pic.png) [web](https://example.org/x)\n"
                         "[gone](docs/missing.md) [bad anchor](docs/a.md#nope)\n"
                         "`[code](not/a/link.md)` [self](#top)\n"
                         "```sh\n[fenced](no/link.md)\n"
                         "harness/setup.sh && ctest --test-dir build\n```\n"
                         "[def]: docs/gone.png\n",
            "docs/a.md": "# A\n\n## The mesh (`opt=`)\n\n## Twice\n\n"
                         "## Twice\n\n[back](../README.md#top) "
                         "[second](#twice-1) [no third](#twice-2)\n",
            "docs/pic.png": "",
            ".ci/run": "set -e\nharness/setup.sh && ctest --test-dir b\n",
            "build/x/b.md": "[ignored](nowhere.md)\n",
        }
        for name, text in files.items():
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        got = sorted(check(root))
        want = sorted([
            "README.md:5: docs/missing.md: no such file",
            "README.md:5: docs/a.md#nope: no heading with anchor #nope in "
            "docs/a.md",
            "README.md:11: docs/gone.png: no such file",
            "README.md: its test command `harness/setup.sh && ctest "
            "--test-dir build` is not a line of .ci/run",
            "docs/a.md:9: #twice-2: no heading with anchor #twice-2 in "
            "docs/a.md",
        ])
        if got != want:
            print("self-test: expected\n  %s\ngot\n  %s" % (
                "\n  ".join(want), "\n  ".join(got)))
            return 1
        with open(os.path.join(root, "README.md"), "a") as f:
            f.write("line\n" * MAX_README_LINES)
        if not any("more than" in m for m in check(root)):
            print("self-test: a README over the limit passed")
            return 1
    print("self-test: ok")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..")
    bad = check(root)
    for m in bad:
        print(m)
    n = len(markdown_files(root))
    print("%d Markdown files checked, %d problems" % (n, len(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
