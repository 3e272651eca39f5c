#!/usr/bin/env python3
"""The `layering` test: the library folders include each other only as
their CMake targets link each other.

    check_layering.py ROOT        check the tree at ROOT (the repository)
    check_layering.py --self-test check the checker on small fake trees

The library is five folders, one CMake library target each (CMakeLists.txt:
npr_algorithms, npr_results, npr_variants, npr_harness, npr_viewer). The only statement
of what may include what is those targets' links: there is no list here to
edit. The checker reads ROOT/CMakeLists.txt and the CMakeLists.txt files it
adds with add_subdirectory(): add_library() and target_sources() for which
target builds which folder (a ${VAR} among their sources expands to what
file(GLOB VAR ...) or file(GLOB_RECURSE VAR ...) set it to, globbed here
as CMake globs them), target_link_libraries() for the links (any
keyword; transitively), target_include_directories() for what each target
puts on the include path. It then reads every #include "..." in the
folders' .c, .cpp and .h files and fails on:

  - a folder whose sources no library target builds, or that two build;
  - a target whose include directories name another library folder (it
    would see that folder's headers without linking it);
  - a header name that exists in two library folders (which one an
    #include "name.h" means would depend on the include path's order);
  - an #include that names no header of the library folders, or reaches
    outside them by a relative path ("../tests/x.h");
  - an #include of a header in folder B from folder A whose target does not
    link B's target, directly or through others;
  - a loop between folders, through their includes or through their
    targets' links.

An include is resolved as the compiler resolves a quoted one: first in the
including file's own folder (with any relative path the name carries),
then in the library folders.
"""

import glob
import os
import re
import shutil
import sys
import tempfile

LIBRARY_FOLDERS = ("algorithms", "results", "variants", "harness", "viewer")
SOURCE_EXT = (".c", ".cpp", ".h", ".hpp")
HEADER_EXT = (".h", ".hpp")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)
DIR_PREFIXES = ("${CMAKE_SOURCE_DIR}/", "${CMAKE_CURRENT_SOURCE_DIR}/",
                "${PROJECT_SOURCE_DIR}/", "./")


# --- CMake, as far as this check needs it ---------------------------------

def cmake_commands(text):
    """(name, [arguments]) for each command call in a CMake file; comments
    dropped, quoted arguments unquoted, nested parentheses kept."""
    i, n = 0, len(text)
    out = []
    while i < n:
        c = text[i]
        if c == "#":
            m = re.match(r"#\[(=*)\[", text[i:])
            if m:
                end = text.find("]" + m.group(1) + "]", i)
                i = n if end < 0 else end + len(m.group(1)) + 2
            else:
                end = text.find("\n", i)
                i = n if end < 0 else end
            continue
        m = re.match(r"[A-Za-z_][A-Za-z0-9_]*", text[i:])
        if not m:
            i += 1
            continue
        name = m.group(0)
        j = i + len(name)
        while j < n and text[j] in " \t":
            j += 1
        if j >= n or text[j] != "(":
            i = j
            continue
        args, cur, depth, k = [], None, 1, j + 1
        while k < n and depth:
            ch = text[k]
            if ch == '"':
                end = k + 1
                while end < n and text[end] != '"':
                    end += 2 if text[end] == "\\" else 1
                cur = (cur or "") + text[k + 1:end]
                k = end + 1
                continue
            if ch == "#" and cur is None:
                end = text.find("\n", k)
                k = n if end < 0 else end
                continue
            if ch == "(":
                depth += 1
            elif ch == ")":
                depth -= 1
                if depth == 0:
                    break
            if ch.isspace() or ch in "()":
                if cur is not None:
                    args.append(cur)
                    cur = None
            else:
                cur = (cur or "") + ch
            k += 1
        if cur is not None:
            args.append(cur)
        out.append((name.lower(), args))
        i = k + 1
    return out


class Project:
    def __init__(self):
        self.sources = {}  # target -> [paths relative to the root]
        self.links = {}    # target -> [items]
        self.incdirs = {}  # target -> [(directory as written, file)]
        self.globs = {}    # variable -> [paths relative to the root]

    def file_glob(self, root, subdir, args):
        """file(GLOB|GLOB_RECURSE VAR [options] patterns...): the files
        CMake would list, relative to the root, sorted as CMake sorts."""
        mode, var, rest = args[0], args[1], args[2:]
        found, i = set(), 0
        while i < len(rest):
            a = rest[i]
            if a in ("LIST_DIRECTORIES", "RELATIVE"):
                i += 2
                continue
            if a in ("CONFIGURE_DEPENDS", "FOLLOW_SYMLINKS"):
                i += 1
                continue
            pat = a
            for pre in DIR_PREFIXES:
                if pat.startswith(pre):
                    pat = pat[len(pre):]
            full = os.path.join(root, subdir, pat)
            rec = mode == "GLOB_RECURSE"
            if rec:
                d, base = os.path.split(full)
                full = os.path.join(d, "**", base)
            for x in glob.glob(full, recursive=rec):
                if os.path.isfile(x):
                    found.add(os.path.relpath(x, root))
            i += 1
        self.globs[var] = sorted(found)

    def read(self, root, subdir=""):
        path = os.path.join(root, subdir, "CMakeLists.txt")
        with open(path, encoding="utf-8") as f:
            commands = cmake_commands(f.read())
        here = os.path.join(root, subdir)
        for name, args in commands:
            if not args:
                continue
            t = args[0]
            if name in ("add_library", "target_sources"):
                if name == "add_library" and "ALIAS" in args:
                    continue
                srcs = self.sources.setdefault(t, [])
                for a in args[1:]:
                    if a in ("STATIC", "SHARED", "MODULE", "OBJECT",
                             "INTERFACE", "PUBLIC", "PRIVATE",
                             "EXCLUDE_FROM_ALL", "IMPORTED", "GLOBAL"):
                        continue
                    m = re.fullmatch(r"\$\{(\w+)\}", a)
                    if m and m.group(1) in self.globs:
                        srcs.extend(self.globs[m.group(1)])
                        continue
                    srcs.append(os.path.normpath(os.path.join(subdir, a)))
            elif name == "file" and len(args) > 2 and \
                    args[0] in ("GLOB", "GLOB_RECURSE"):
                self.file_glob(root, subdir, args)
            elif name == "target_link_libraries":
                self.links.setdefault(t, []).extend(args[1:])
            elif name == "target_include_directories":
                self.incdirs.setdefault(t, []).extend(
                    (a, path) for a in args[1:])
            elif name == "add_subdirectory":
                sub = os.path.normpath(os.path.join(subdir, args[0]))
                if os.path.isfile(os.path.join(root, sub, "CMakeLists.txt")):
                    self.read(root, sub)
        return self

    def linked(self, target):
        """Every target `target` links, directly or through others."""
        seen, todo = set(), [target]
        while todo:
            for item in self.links.get(todo.pop(), []):
                if item in self.sources and item not in seen:
                    seen.add(item)
                    todo.append(item)
        return seen


# --- the check ------------------------------------------------------------

def folder_of(relpath):
    return relpath.split(os.sep, 1)[0]


def cycles(graph):
    """The strongly connected components of more than one node, each as a
    sorted list (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def check(root, folders=LIBRARY_FOLDERS, quiet=False):
    """The violations found in the tree at root, as lines of text."""
    errors = []
    project = Project().read(root)

    # Which target builds which folder.
    builders = {f: set() for f in folders}
    for target, srcs in project.sources.items():
        for s in srcs:
            if folder_of(s) in builders:
                builders[folder_of(s)].add(target)
    target_of = {}
    for f in folders:
        if len(builders[f]) != 1:
            errors.append("%s/: built by %s; each library folder must be "
                          "the sources of exactly one library target"
                          % (f, ", ".join(sorted(builders[f])) or "no "
                             "library target"))
        else:
            target_of[f] = next(iter(builders[f]))

    # Include directories: a target's own folder only.
    for f, t in sorted(target_of.items()):
        for d, where in project.incdirs.get(t, []):
            p = d
            for pre in DIR_PREFIXES:
                if p.startswith(pre):
                    p = p[len(pre):]
            p = os.path.normpath(p).split(os.sep)[0] if p else p
            if p in folders and p != f:
                errors.append("%s: %s lists %s/ among its include "
                              "directories; a layer sees another folder's "
                              "headers only by linking its target"
                              % (os.path.relpath(where, root), t, p))

    # The headers of each folder, and names found in two.
    files = {f: sorted(x for x in os.listdir(os.path.join(root, f))
                       if x.endswith(SOURCE_EXT)
                       and os.path.isfile(os.path.join(root, f, x)))
             if os.path.isdir(os.path.join(root, f)) else []
             for f in folders}
    holders = {}
    for f in folders:
        for x in files[f]:
            if x.endswith(HEADER_EXT):
                holders.setdefault(x, []).append(f)
    for name, fs in sorted(holders.items()):
        if len(fs) > 1:
            errors.append("%s is a header of %s: ambiguous; rename one"
                          % (name, " and ".join(f + "/" for f in fs)))

    # Every include, resolved to its folder.
    graph = {f: set() for f in folders}
    reach = {f: project.linked(t) for f, t in target_of.items()}
    for f in folders:
        for x in files[f]:
            rel = os.path.join(f, x)
            with open(os.path.join(root, rel), encoding="utf-8",
                      errors="replace") as fh:
                text = fh.read()
            for m in INCLUDE_RE.finditer(text):
                name = m.group(1)
                line = text.count("\n", 0, m.start()) + 1
                where = "%s:%d: #include \"%s\"" % (rel, line, name)
                own = os.path.normpath(os.path.join(f, name))
                if os.path.isfile(os.path.join(root, own)):
                    to = folder_of(own)
                    if to not in folders:
                        errors.append("%s reaches outside the library "
                                      "folders (%s)" % (where, own))
                        continue
                else:
                    found = [g for g in folders if os.path.isfile(
                        os.path.join(root, g, name))]
                    if not found:
                        errors.append("%s: no library folder has this "
                                      "header" % where)
                        continue
                    if len(found) > 1:
                        continue  # reported above as ambiguous
                    to = found[0]
                if to == f:
                    continue
                graph[f].add(to)
                if f in target_of and to in target_of and \
                        target_of[to] not in reach[f]:
                    errors.append("%s: %s/ includes %s/, but %s does not "
                                  "link %s" % (where, f, to, target_of[f],
                                               target_of[to]))

    for comp in cycles(graph):
        errors.append("a loop of includes between %s"
                      % ", ".join(c + "/" for c in comp))
    tgraph = {t: {x for x in project.links.get(t, []) if x in
                  target_of.values()} for t in target_of.values()}
    for comp in cycles(tgraph):
        errors.append("a loop of links between %s" % ", ".join(comp))

    if not quiet:
        for f in folders:
            print("%-12s %-16s includes %s" % (
                f + "/", target_of.get(f, "?"),
                ", ".join(sorted(g + "/" for g in graph[f])) or "nothing "
                "outside itself"))
    return errors


# --- the checker's own test -----------------------------------------------

def write_tree(root, cmake, tree):
    with open(os.path.join(root, "CMakeLists.txt"), "w") as f:
        f.write(cmake)
    for path, text in tree.items():
        os.makedirs(os.path.dirname(os.path.join(root, path)), exist_ok=True)
        with open(os.path.join(root, path), "w") as f:
            f.write(text)


GOOD_CMAKE = """
add_library(low STATIC low/a.c)   # the bottom
target_include_directories(low PUBLIC low)
add_library(high STATIC high/b.c)
target_include_directories(high PUBLIC ${CMAKE_SOURCE_DIR}/high)
target_link_libraries(high PUBLIC low)
"""
GOOD_TREE = {
    "low/a.h": "int a(void);\n",
    "low/a.c": '#include "a.h"\nint a(void) { return 1; }\n',
    "high/b.h": '#include "a.h"\nint b(void);\n',
    "high/b.c": '#include "b.h"\n#include "a.h"\n'
                'int b(void) { return a(); }\n',
}


def self_test():
    cases = [
        ("a tree that keeps its layers", GOOD_CMAKE, {}, None),
        ("an upward include", GOOD_CMAKE,
         {"low/a.c": '#include "a.h"\n#include "b.h"\n'},
         "low/ includes high/, but low does not link high"),
        ("an upward include by a relative path", GOOD_CMAKE,
         {"low/a.c": '#include "../high/b.h"\n'},
         "low/ includes high/, but low does not link high"),
        ("a loop that both links allow",
         GOOD_CMAKE + "target_link_libraries(low PRIVATE high)\n",
         {"low/a.c": '#include "b.h"\n'},
         "a loop of includes between high/, low/"),
        ("a header name in two folders", GOOD_CMAKE,
         {"high/a.h": "int a2(void);\n"}, "ambiguous"),
        ("another folder on a target's include path",
         GOOD_CMAKE.replace("(low PUBLIC low)", "(low PUBLIC low high)"),
         {}, "low lists high/ among its include directories"),
        ("an include of no library header", GOOD_CMAKE,
         {"low/a.c": '#include "nowhere.h"\n'},
         "no library folder has this header"),
        ("a folder built from file(GLOB)",
         GOOD_CMAKE.replace("add_library(high STATIC high/b.c)",
                            "file(GLOB HIGH CONFIGURE_DEPENDS high/*.c)\n"
                            "add_library(high STATIC ${HIGH})"), {}, None),
        ("an upward include from a globbed folder",
         GOOD_CMAKE.replace("add_library(low STATIC low/a.c)",
                            "file(GLOB LOW CONFIGURE_DEPENDS low/*.c)\n"
                            "add_library(low STATIC ${LOW})"),
         {"low/a.c": '#include "a.h"\n#include "b.h"\n'},
         "low/ includes high/, but low does not link high"),
        ("a glob that matches nothing",
         GOOD_CMAKE.replace("add_library(high STATIC high/b.c)",
                            "file(GLOB HIGH high/*.cc)\n"
                            "add_library(high STATIC ${HIGH})"), {},
         "high/: built by no library target"),
        ("a folder no target builds",
         GOOD_CMAKE.replace("add_library(high STATIC high/b.c)",
                            "add_executable(high high/b.c)"), {},
         "high/: built by no library target"),
    ]
    failed = 0
    for what, cmake, change, expect in cases:
        root = tempfile.mkdtemp(prefix="npr-layering-")
        try:
            tree = dict(GOOD_TREE)
            tree.update(change)
            write_tree(root, cmake, tree)
            errors = check(root, ("low", "high"), quiet=True)
        finally:
            shutil.rmtree(root)
        if expect is None:
            ok = not errors
        else:
            ok = any(expect in e for e in errors)
        print("%s: %s%s" % ("ok" if ok else "FAILED", what,
                            "" if ok else " -> %r" % errors))
        failed += not ok
    return failed


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        failed = self_test()
        print("self-test: %s" % ("FAILED" if failed else "passed"))
        return 1 if failed else 0
    if len(argv) != 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    errors = check(argv[1])
    for e in errors:
        print("layering: " + e)
    print("layering: %s" % ("%d violation%s" % (len(errors),
                            "" if len(errors) == 1 else "s")
                            if errors else "the folders keep their layers"))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
