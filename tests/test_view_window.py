#!/usr/bin/env python3
"""The `view_window` test: nprbench view in a real window under Xvfb,
driven by key events sent through XTEST (xdotool), as a person's keyboard
sends them, and looked at through screenshots of the window (ImageMagick's
import).

    test_view_window.py NPRBENCH

It checks that the window's title begins with "nprbench", that h hides
and shows the panel, that a turns the model (the window's pixels change,
and d turns it back), that x leaves only lines and brings the faces back, and that
space ends the process with status 0. Then, in a window where the panel
leaves room beside it, that the model is drawn there, centred, and in
the whole window, centred, once h hides the panel, and beside it again
once h shows it and the window is made wider. Waits poll for the
change asked for, with a generous limit, so that the test does not
depend on speed.
"""

import os
import subprocess
import sys
import tempfile
import time

LIMIT_S = 120.0


def run(*args):
    return subprocess.run(args, check=True, capture_output=True,
                          text=True).stdout.strip()


def shot(win, path):
    run("import", "-window", win, path)
    return path


def differ(a, b):
    """Pixels that differ between two screenshots (ImageMagick's AE)."""
    p = subprocess.run(["compare", "-metric", "AE", a, b, "null:"],
                       capture_output=True, text=True)
    return int(float(p.stderr.split()[0]))


def white(path):
    """The fraction of a screenshot's pixels that are pure white: the cell's
    background, which the window shows only once the first model is set
    up and drawn (before, the window's own grey)."""
    out = run("convert", path, "-fill", "black", "+opaque", "white",
              "-format", "%[fx:mean]", "info:")
    return float(out)


def wait_for(win, tmp, name, pred):
    """Screenshots until pred(path) holds; fails after LIMIT_S."""
    t0 = time.monotonic()
    n = 0
    while time.monotonic() - t0 < LIMIT_S:
        n += 1
        path = shot(win, os.path.join(tmp, "%s-%d.png" % (name, n)))
        if pred(path):
            return path
        time.sleep(0.1)
    sys.exit("view_window: %s: not seen within %.0f s" % (name, LIMIT_S))


def layout(path):
    """Where a screenshot shows the cell and the model in it: the first
    column right of the last column that is all the window's clear grey
    (0.2: neither panel nor cell; 0 when there is none), and the bounding
    box (x0, y0, x1, y1) of the pixels right of it that are not the
    cell's white background."""
    w, h = map(int, run("identify", "-format", "%w %h", path).split())
    px = subprocess.run(["convert", path, "-depth", "8", "rgb:-"],
                        check=True, capture_output=True).stdout
    rows = [px[3 * w * y:3 * w * (y + 1)] for y in range(h)]
    grey = bytes([51, 51, 51])
    start = 0
    for x in range(w):
        if all(r[3 * x:3 * x + 3] == grey for r in rows):
            start = x + 1
    box = [w, h, -1, -1]
    white = bytes([255, 255, 255])
    for y, r in enumerate(rows):
        for x in range(start, w):
            if r[3 * x:3 * x + 3] != white:
                box = [min(box[0], x), min(box[1], y), max(box[2], x),
                       max(box[3], y)]
    return w, start, box


def centred(what, lo, hi, a, b):
    """The box's span a..b is centred in lo..hi (2 pixels: the sphere's
    silhouette is a polygon)."""
    if abs((a + b) / 2.0 - (lo + hi - 1) / 2.0) > 2.0:
        sys.exit("view_window: %s: the model spans x %d to %d, not centred "
                 "in %d to %d" % (what, a, b, lo, hi - 1))


def framing(binary, tmp):
    """At 900x500 the panel (430 wide) leaves 446..899 free."""
    proc = subprocess.Popen([binary, "view", "--size", "900x500", "--out",
                             tmp, "model=sphere:shade=gooch.vertex"])
    try:
        win = run("xdotool", "search", "--sync", "--onlyvisible", "--name",
                  "^nprbench").split()[0]
        run("xdotool", "windowfocus", "--sync", win)
        beside = wait_for(win, tmp, "beside", lambda p: white(p) > 0.1)
        w, start, box = layout(beside)
        print("view_window: with the panel, the cell from x %d, the model "
              "%s" % (start, box))
        if not 400 < start < w - 300:
            sys.exit("view_window: no gap right of the panel (cell from x "
                     "%d)" % start)
        centred("beside the panel", start, w, box[0], box[2])
        start_beside = start
        key(win, "h")
        whole = wait_for(win, tmp, "whole",
                         lambda p: layout(p)[1] == 0)
        w, start, box2 = layout(whole)
        print("view_window: without it, the model %s" % box2)
        centred("without the panel", 0, w, box2[0], box2[2])
        if abs((box2[3] - box2[1]) - (box[3] - box[1])) > 1:
            sys.exit("view_window: the model's height changed with the "
                     "panel: %s, %s" % (box, box2))
        # the panel back, then a wider window: framed beside it again
        key(win, "h")
        wait_for(win, tmp, "back", lambda p: layout(p)[1] == start_beside)
        run("xdotool", "windowsize", "--sync", win, "1000", "500")

        def redrawn(p):  # a frame the viewer drew at the new size: the
            # window's new columns are no longer what X left there
            w, start, b = layout(p)
            return (w == 1000 and start == start_beside and
                    abs(b[1] - box[1]) <= 1 and abs(b[3] - box[3]) <= 1)
        wide = wait_for(win, tmp, "wide", redrawn)
        w, start, box3 = layout(wide)
        print("view_window: in a 1000x500 window, the model %s" % box3)
        centred("beside the panel, resized", start, w, box3[0], box3[2])
        key(win, "space")
        rc = proc.wait(timeout=LIMIT_S)
        if rc != 0:
            sys.exit("view_window: space ended the viewer with status %d"
                     % rc)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def key(win, k):
    """k through XTEST, as a keyboard types it, to the window with the
    focus (given it again first). Not `key --window`: that sends
    synthetic events with XSendEvent instead."""
    run("xdotool", "windowfocus", "--sync", win)
    run("xdotool", "key", k)


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="nprbench-view-window-")
    proc = subprocess.Popen([binary, "view", "--size", "320x320", "--out",
                             tmp, "model=sphere:shade=gooch.vertex"])
    try:
        win = run("xdotool", "search", "--sync", "--onlyvisible", "--name",
                  "^nprbench").split()[0]
        title = run("xdotool", "getwindowname", win)
        if not title.startswith("nprbench"):
            sys.exit("view_window: the window's title is %r" % title)
        run("xdotool", "windowfocus", "--sync", win)
        # First the model, drawn under the panel, which leaves no room
        # beside it at 320x320 (keys sent before the window shows it
        # could be lost).
        wait_for(win, tmp, "ready", lambda p: white(p) > 0.02)
        # The panel's numbers change every frame; h hides it, and then
        # two screenshots in a row agree.
        key(win, "h")
        last = [shot(win, os.path.join(tmp, "start.png"))]

        def settled(p):  # the model is shown, and two frames agree
            same = differ(last[0], p) == 0 and white(p) > 0.1
            last[0] = p
            return same
        s1 = wait_for(win, tmp, "s0", settled)
        key(win, "h")  # the panel is back
        wait_for(win, tmp, "s1", lambda p: differ(s1, p) > 1000)
        key(win, "h")
        wait_for(win, tmp, "s1b", lambda p: differ(s1, p) == 0)
        key(win, "a")  # the model turns
        wait_for(win, tmp, "s2", lambda p: differ(s1, p) > 100)
        key(win, "d")  # and back
        wait_for(win, tmp, "s3", lambda p: differ(s1, p) == 0)
        key(win, "x")  # lines only: far fewer non-white pixels
        wait_for(win, tmp, "s4", lambda p: differ(s1, p) > 1000)
        key(win, "x")
        wait_for(win, tmp, "s5", lambda p: differ(s1, p) == 0)
        key(win, "space")
        rc = proc.wait(timeout=LIMIT_S)
        if rc != 0:
            sys.exit("view_window: space ended the viewer with status %d"
                     % rc)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    framing(binary, tmp)
    print("view_window: a, d, h, x and space did what they say, and the "
          "model is framed beside the panel, without it and resized (%s)"
          % tmp)


if __name__ == "__main__":
    main()
