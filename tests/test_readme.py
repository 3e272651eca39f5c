#!/usr/bin/env python3
"""The README's copy-paste blocks work as written.

usage: test_readme.py NPRBENCH README [--tmp DIR] [--only NAME]
       test_readme.py --self-test

A block is tested when the line `<!-- readme-test: NAME -->` stands
right before its ```sh fence (blank lines between are allowed). Each
such block runs in bash with -e and -o pipefail, as a user pasting it
would see it stop at the first command that fails, where the README's
reader stands after its two commands: in the repository's root, with
nprbench on PATH. The root is a fresh directory of its own (under --tmp,
default the system's) holding a link to each entry of the README's
folder but .git and build trees, and `build`, a link to NPRBENCH's
folder (the build under test); so `build/nprbench`, `examples/...` and
`cmake --install build` work, and a file or folder a block makes at the
top (`--out first`, `prefix/`) lands in that directory, not in the
checkout (one made inside a linked folder would not: blocks should not
write there). NPRBENCH's folder is also first on PATH.
The blocks run in the README's order, each in its own directory, so
none depends on another.

A marker followed by an HTML comment that starts with TODO instead of a
block is pending: it is named on stdout and not run (the README's GLSL
and plugin blocks are written from the helpers' reports). A marker
followed by anything else, a marker name used twice, or no marker at
all is an error.

Prints each block, then its output; exits 1 when a block exits non-zero
(its directory is kept and named) or the markers are wrong, 0 otherwise.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

MARKER = re.compile(r"^<!-- readme-test: ([A-Za-z0-9._-]+) -->\s*$")
BLOCK_TIMEOUT_S = 600


def blocks(text):
    """([(name, line, code)], [pending names], [errors]) of a README."""
    lines = text.split("\n")
    found, pending, errors, names = [], [], [], set()
    for i, line in enumerate(lines):
        m = MARKER.match(line)
        if not m:
            continue
        name = m.group(1)
        if name in names:
            errors.append("line %d: readme-test %s is used twice" % (i + 1,
                                                                     name))
        names.add(name)
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        after = lines[j].strip() if j < len(lines) else ""
        if after.startswith("<!-- TODO"):
            pending.append(name)
            continue
        if after != "```sh":
            errors.append("line %d: readme-test %s is not followed by a "
                          "```sh block" % (i + 1, name))
            continue
        k = j + 1
        while k < len(lines) and lines[k].strip() != "```":
            k += 1
        if k == len(lines):
            errors.append("line %d: readme-test %s: its block has no "
                          "closing ```" % (j + 1, name))
            continue
        found.append((name, j + 2, "\n".join(lines[j + 1:k]) + "\n"))
    if not names:
        errors.append("no <!-- readme-test: NAME --> marker")
    return found, pending, errors


def fresh_root(name, repo, bindir, tmp):
    """A new directory that reads as the repository's root after the two
    commands: links to repo's entries, and build linked to bindir."""
    d = tempfile.mkdtemp(prefix="readme-%s-" % name, dir=tmp)
    for entry in sorted(os.listdir(repo)):
        if entry == ".git" or entry.startswith("build"):
            continue
        os.symlink(os.path.join(repo, entry), os.path.join(d, entry))
    os.symlink(bindir, os.path.join(d, "build"))
    return d


def run_block(name, code, nprbench, repo, tmp):
    """Runs one block in a fresh root; (exit status, directory)."""
    bindir = os.path.dirname(os.path.abspath(nprbench))
    d = fresh_root(name, repo, bindir, tmp)
    env = dict(os.environ)
    env["PATH"] = bindir + os.pathsep + env.get("PATH", "")
    script = d + ".sh"  # beside the root, not among its entries
    with open(script, "w", encoding="utf-8") as f:
        f.write(code)
    try:
        rc = subprocess.run(["bash", "-e", "-o", "pipefail", script], cwd=d,
                            env=env, stdin=subprocess.DEVNULL,
                            timeout=BLOCK_TIMEOUT_S).returncode
    except subprocess.TimeoutExpired:
        print("readme-test %s: still running after %d s" % (name,
                                                            BLOCK_TIMEOUT_S))
        rc = 124
    if rc == 0:
        os.remove(script)
    return rc, d


def run(nprbench, readme, tmp=None, only=None):
    """Runs the README's marked blocks; the exit status."""
    with open(readme, encoding="utf-8") as f:
        found, pending, errors = blocks(f.read())
    if tmp:
        os.makedirs(tmp, exist_ok=True)
    failed = 0
    for name, line, code in found:
        if only and name != only:
            continue
        print("=== readme-test %s (%s:%d)\n%s---" % (
            name, os.path.basename(readme), line, code), flush=True)
        rc, d = run_block(name, code, nprbench,
                          os.path.dirname(os.path.abspath(readme)), tmp)
        if rc == 0:
            shutil.rmtree(d, ignore_errors=True)
            print("=== readme-test %s: ok" % name)
        else:
            failed += 1
            print("=== readme-test %s: FAILED, exit status %d (its "
                  "directory and script are kept: %s, %s.sh)" % (name, rc,
                                                                 d, d))
    for name in pending:
        print("=== readme-test %s: PENDING (a TODO, no block yet)" % name)
    for e in errors:
        print("%s: %s" % (readme, e))
    print("%d blocks run, %d failed, %d pending" % (
        len(found) if not only else sum(n == only for n, _, _ in found),
        failed, len(pending)))
    return 1 if failed or errors else 0


def self_test():
    """A passing block passes, a failing one fails at the command that
    fails, each in a fresh root of its own (the README's folder's
    entries, build as NPRBENCH's folder, which is on PATH, writes kept
    out of the folder), and a marker without a block is an error."""
    with tempfile.TemporaryDirectory() as root:
        bindir = os.path.join(root, "bin")
        os.makedirs(bindir)
        fake = os.path.join(bindir, "nprbench")
        with open(fake, "w") as f:
            f.write("#!/bin/sh\necho \"fake nprbench $*\"\n")
        os.chmod(fake, 0o755)
        os.makedirs(os.path.join(root, "examples"))
        with open(os.path.join(root, "examples", "e.txt"), "w") as f:
            f.write("example\n")
        cases = {
            "pass": "# T\n\n<!-- readme-test: one -->\n\n```sh\n"
                    "grep -q example examples/e.txt\n"
                    "test ! -e .git\n"
                    "nprbench run -b x > out.txt\n"
                    "grep -q 'fake nprbench run -b x' out.txt\n"
                    "build/nprbench list | grep -q 'fake nprbench list'\n"
                    "```\n"
                    "<!-- readme-test: two -->\n```sh\ntest ! -e out.txt\n"
                    "```\n<!-- readme-test: later -->\n<!-- TODO: -->\n",
            "fail": "<!-- readme-test: stops -->\n```sh\nfalse\n"
                    "touch never\n```\n",
            "pipe": "<!-- readme-test: pipe -->\n```sh\n"
                    "false | cat\n```\n",
            "noblock": "<!-- readme-test: x -->\nsome text\n```sh\ntrue\n"
                       "```\n",
            "twice": "<!-- readme-test: x -->\n```sh\ntrue\n```\n"
                     "<!-- readme-test: x -->\n```sh\ntrue\n```\n",
            "none": "# no markers\n```sh\ntrue\n```\n",
        }
        want = {"pass": 0, "fail": 1, "pipe": 1, "noblock": 1, "twice": 1,
                "none": 1}
        os.makedirs(os.path.join(root, ".git"))
        bad = 0
        for case, text in cases.items():
            path = os.path.join(root, case + ".md")
            with open(path, "w") as f:
                f.write(text)
            tmp = os.path.join(root, "build-tmp-" + case)
            got = run(fake, path, tmp)
            if got != want[case]:
                print("self-test: %s gave %d, not %d" % (case, got,
                                                         want[case]))
                bad = 1
            if case == "pass" and os.path.exists(
                    os.path.join(root, "out.txt")):
                print("self-test: a block wrote into the README's folder")
                bad = 1
            if case == "fail":
                left = [os.path.join(tmp, d) for d in os.listdir(tmp)
                        if os.path.isdir(os.path.join(tmp, d))]
                if len(left) != 1 or os.path.exists(
                        os.path.join(left[0], "never")):
                    print("self-test: the failing block did not stop at "
                          "its failing command, or left no directory")
                    bad = 1
        print("self-test: %s" % ("FAILED" if bad else "ok"))
        return bad


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    args, tmp, only = [], None, None
    it = iter(argv[1:])
    for a in it:
        if a == "--tmp":
            tmp = next(it, None)
        elif a == "--only":
            only = next(it, None)
        else:
            args.append(a)
    if len(args) != 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    return run(args[0], args[1], tmp, only)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
