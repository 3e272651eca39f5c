#!/usr/bin/env python3
"""The run report's page in a browser: `nprbench report` (results/report.c).

Proves, on a small real run (three sphere cells, one with lines, two with
ref=on, all keeping their captured frames for the contact sheets):
- `nprbench run` writes report/index.html and report/summary.md, and
  `nprbench report DIR` writes them again with exit status 0;
- index.html is self-contained: every src/href (and CSS url()) is a
  relative path to a non-empty file inside report/, none points to the
  network, no external stylesheet; the SVG plots it shows reference
  nothing outside themselves; it shows at least one contact sheet
  (sheets/) and, with gnuplot on PATH, at least one plot (plots/);
- headless Chromium loads it with no console message at all (Chromium's
  log does not say a message's level, and the page has no script of its
  own, so any message, an uncaught error included, fails), and every
  <img> of it loads and decodes (complete, naturalWidth > 0);
- its table.cells, as Chromium parsed it, has one <tr data-cell=N> per
  runs.csv row whose <td>s are that row's fields, exactly, for the
  columns its <th>s name; summary.md's table of cells holds the same;
- with no gnuplot on PATH, `nprbench report` still exits 0 and writes the
  page and the table (and nothing on it is broken), and both its stderr
  and the page say gnuplot was not found and the plots were skipped;
- the report writes the run's ratios.csv, one row per runs.csv row in its
  order, and the page says how a ratio and its interval are computed; for
  a copy of the run without reps.csv (an older run) `nprbench report`
  still exits 0, and the page says reps.csv is missing.

usage:
  test_report_html.py NPRBENCH SCRATCH_DIR   the test (CTest: report_html)
  test_report_html.py --check RUN_DIR [--no-gnuplot]
      only the page checks, on a run directory that already holds runs.csv
      and report/ (for trying the checks on a hand-made page); with
      --no-gnuplot, those of a report made without gnuplot

Chromium comes from harness/setup.sh (Debian package chromium); without it
the test fails, it does not skip.
"""

import csv
import html.parser
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.parse

SPECS = [
    'model=sphere:shade=gooch.vertex,cel.texture:frames=20:warmup=2:'
    'repeat=2:captures=3:size=128x128:ref=on:save=frames',
    'model=sphere:shade=gooch.vertex:lines=silhouette.cached:frames=20:'
    'warmup=2:repeat=2:captures=3:size=128x128:save=frames',
]
NCELLS = 3
# Columns the cells table must show whatever else it chooses to.
REQUIRED_COLUMNS = ('model', 'shade', 'lines', 'fps', 'status')
CHECK_ID = 'npr-imgcheck'


class Failed(Exception):
    """A check that the rest of the test cannot go on without."""


failures = []


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg, flush=True)


def fatal(msg):
    fail(msg)
    raise Failed(msg)


def show(s, limit=2000):
    s = s if len(s) <= limit else s[:limit] + '... (%d more chars)' % (
        len(s) - limit)
    return '    ' + s.replace('\n', '\n    ')


# --- runs.csv ---------------------------------------------------------------

def read_runs_csv(run_dir):
    """(header, rows): rows as dicts of the header's columns, text as is."""
    path = os.path.join(run_dir, 'runs.csv')
    try:
        with open(path, newline='', encoding='utf-8') as f:
            r = csv.reader(f)
            header = next(r)
            rows = []
            for i, fields in enumerate(r, 2):
                if len(fields) != len(header):
                    fatal('%s line %d: %d fields, the header has %d'
                          % (path, i, len(fields), len(header)))
                rows.append(dict(zip(header, fields)))
    except (OSError, StopIteration) as e:
        fatal('cannot read %s: %s' % (path, e))
    return header, rows


# --- running things ---------------------------------------------------------

def run_cmd(argv, timeout, env=None, echo=True):
    """argv's (exit status, stdout, stderr); its output goes to ours, so a
    sanitizer report in it reaches CTest."""
    print('$ ' + ' '.join(argv), flush=True)
    t0 = time.monotonic()
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         env=env, start_new_session=True, text=True,
                         errors='replace')
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        fatal('%s did not finish in %d s; its stderr:\n%s'
              % (argv[0], timeout, show(err)))
    if echo:
        sys.stdout.write(out + err)
    print('  (exit status %d, %.1f s)' % (p.returncode,
                                          time.monotonic() - t0), flush=True)
    return p.returncode, out, err


def find_chromium():
    for name in ('chromium', 'chromium-browser'):
        path = shutil.which(name)
        if path:
            return path
    fatal('chromium is not on PATH: run harness/setup.sh, which installs '
          'the Debian package chromium')


chrome_runs = 0


def chromium_dump(chromium, page, scratch):
    """(DOM as Chromium serialises it, console lines of its log)."""
    global chrome_runs
    chrome_runs += 1
    profile = os.path.join(scratch, 'chromium-profile-%d' % chrome_runs)
    shutil.rmtree(profile, ignore_errors=True)
    argv = [chromium, '--headless', '--no-sandbox', '--disable-gpu',
            '--no-first-run', '--disable-extensions', '--disable-dev-shm-usage',
            '--enable-logging=stderr', '--v=0', '--window-size=1280,1024',
            '--virtual-time-budget=5000', '--user-data-dir=' + profile,
            '--dump-dom', 'file://' + urllib.parse.quote(os.path.abspath(page))]
    rc, dom, err = run_cmd(argv, 120, echo=False)
    shutil.rmtree(profile, ignore_errors=True)
    if rc != 0 or '<html' not in dom.lower():
        fatal('chromium --dump-dom %s: exit status %d, %d characters of DOM; '
              'its stderr:\n%s' % (page, rc, len(dom), show(err)))
    console = [l for l in err.splitlines() if 'INFO:CONSOLE' in l]
    return dom, console


# --- reading the page -------------------------------------------------------

URL_ATTRS = ('src', 'href', 'srcset', 'poster', 'data', 'action',
             'background', 'xlink:href', 'formaction', 'cite', 'manifest')
CSS_URL = re.compile(r'''url\(\s*(['"]?)(.*?)\1\s*\)|@import\s+(['"])(.*?)\3''',
                     re.I | re.S)


class PageRefs(html.parser.HTMLParser):
    """Every URL the page refers to: (where, url); external stylesheets."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.refs, self.stylesheets, self.imgs = [], [], []
        self.in_style = False

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            value = value or ''
            if name in URL_ATTRS:
                urls = ([u.strip().split()[0] for u in value.split(',')
                         if u.strip()] if name == 'srcset' else [value])
                for u in urls:
                    self.refs.append(('<%s %s>' % (tag, name), u))
            elif name == 'style':
                self.css(value, '<%s style>' % tag)
        a = dict(attrs)
        if tag == 'img':
            self.imgs.append(a.get('src') or '')
        if tag == 'link' and 'stylesheet' in (a.get('rel') or '').lower():
            self.stylesheets.append(a.get('href') or '')
        if tag == 'style':
            self.in_style = True

    def handle_endtag(self, tag):
        if tag == 'style':
            self.in_style = False

    def handle_data(self, data):
        if self.in_style:
            self.css(data, '<style>')

    def css(self, text, where):
        for m in CSS_URL.finditer(text):
            self.refs.append((where + ' url()', m.group(2) or m.group(4)))


def is_network(url):
    u = url.strip().lower()
    return u.startswith('//') or re.match(r'[a-z][a-z0-9+.-]*:', u) and \
        not u.startswith(('data:', 'file:'))


def check_ref(report_dir, where, url, what='index.html'):
    """A reference must be a relative path to a non-empty file inside
    report/ (a '#fragment' alone and data: URLs are self-contained)."""
    u = url.strip()
    if u == '' or u.startswith('#') or u.lower().startswith('data:'):
        return
    if is_network(u):
        fail('%s %s refers to the network: %r (the report must be '
             'self-contained: relative paths inside report/ only)'
             % (what, where, url))
        return
    if re.match(r'[a-zA-Z][a-zA-Z0-9+.-]*:', u) or u.startswith('/'):
        fail('%s %s is not a relative path: %r' % (what, where, url))
        return
    path = urllib.parse.unquote(urllib.parse.urlsplit(u).path)
    full = os.path.realpath(os.path.join(report_dir, path))
    root = os.path.realpath(report_dir)
    if not full.startswith(root + os.sep):
        fail('%s %s points outside report/: %r (resolves to %s)'
             % (what, where, url, full))
    elif not os.path.isfile(full):
        fail('%s %s: %r is not a file (expected %s to exist)'
             % (what, where, url, full))
    elif os.path.getsize(full) == 0:
        fail('%s %s: %r is an empty file' % (what, where, url))


def check_svg(report_dir, rel):
    """An SVG shown as an image must refer to nothing outside itself."""
    path = os.path.join(report_dir, urllib.parse.unquote(rel))
    try:
        text = open(path, encoding='utf-8', errors='replace').read()
    except OSError:
        return  # check_ref said so
    for m in re.finditer(r'''(?:xlink:)?href\s*=\s*(["'])(.*?)\1''', text):
        u = m.group(2).strip()
        if u.startswith('#') or u.lower().startswith('data:'):
            continue
        fail('%s refers to %r: an image shown in the page can load nothing '
             'else' % (rel, u))
    for m in CSS_URL.finditer(text):
        u = (m.group(2) or m.group(4)).strip()
        if not u.startswith('#') and not u.lower().startswith('data:'):
            fail('%s refers to %r in its CSS' % (rel, u))


def check_static(report_dir, page_text, need_plot, need_sheet):
    p = PageRefs()
    p.feed(page_text)
    p.close()
    for href in p.stylesheets:
        fail('index.html loads a stylesheet (<link rel=stylesheet href=%r>); '
             'its CSS must be inline' % href)
    for where, url in p.refs:
        check_ref(report_dir, where, url)
    for src in p.imgs:
        if urllib.parse.urlsplit(src).path.lower().endswith('.svg') and \
                not is_network(src):
            check_svg(report_dir, urllib.parse.urlsplit(src).path)
    plots = [s for s in p.imgs if s.startswith('plots/')]
    if need_plot and not plots:
        fail('gnuplot is on PATH but index.html shows no plot: expected an '
             '<img src="plots/..."> among its %d images %r'
             % (len(p.imgs), p.imgs))
    if need_sheet and not [s for s in p.imgs if s.startswith('sheets/')]:
        fail('the run kept its captured frames (save=frames) but index.html '
             'shows no contact sheet: expected an <img src="sheets/..."> '
             'among its %d images %r' % (len(p.imgs), p.imgs))
    return p.imgs


class CellsTable(html.parser.HTMLParser):
    """The <table class="cells">s: their <th> texts and rows."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tables = []   # each: {'head': [...], 'rows': [(data-cell, [td])]}
        self.depth = 0     # table nesting, inside a cells table
        self.section = None
        self.row = None
        self.text = None   # the th/td being read
        self.kind = None
        self.stray = []    # body rows without data-cell, th in body rows
        self.pre = {}      # <pre id=...> texts
        self.pre_id = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == 'pre' and a.get('id'):
            self.pre_id = a['id']
            self.pre[self.pre_id] = ''
        if tag == 'table':
            if self.depth:
                self.depth += 1
            elif 'cells' in (a.get('class') or '').split():
                self.depth = 1
                self.tables.append({'head': [], 'rows': []})
                self.section = None
            return
        if self.depth != 1:
            return
        if tag in ('thead', 'tbody', 'tfoot'):
            self.section = tag
        elif tag == 'tr':
            self.row = {'cell': a.get('data-cell'), 'th': [], 'td': []}
        elif tag in ('th', 'td') and self.row is not None:
            self.text, self.kind = [], tag

    def handle_endtag(self, tag):
        if tag == 'pre':
            self.pre_id = None
        if not self.depth:
            return
        if tag == 'table':
            self.depth -= 1
            return
        if self.depth != 1:
            return
        t = self.tables[-1]
        if tag in ('th', 'td') and self.text is not None:
            self.row[self.kind].append(''.join(self.text))
            self.text = None
        elif tag == 'tr' and self.row is not None:
            r, self.row = self.row, None
            if self.section == 'thead':
                t['head'].append(r['th'] + r['td'])
            elif r['cell'] is None:
                self.stray.append('a row with no data-cell: %r'
                                  % (r['th'] + r['td']))
            else:
                if r['th']:
                    self.stray.append('row data-cell=%s has <th>s %r'
                                      % (r['cell'], r['th']))
                t['rows'].append((r['cell'], r['td']))

    def handle_data(self, data):
        if self.text is not None:
            self.text.append(data)
        if self.pre_id is not None:
            self.pre[self.pre_id] += data


def check_cells(dom, header, rows, what):
    """The cells table of the DOM Chromium built against runs.csv."""
    p = CellsTable()
    p.feed(dom)
    p.close()
    if len(p.tables) != 1:
        fail('%s: expected one <table class="cells">, found %d'
             % (what, len(p.tables)))
        if not p.tables:
            return None
    t = p.tables[0]
    for s in p.stray:
        fail('%s: table.cells has %s' % (what, s))
    if len(t['head']) != 1 or not t['head'][0]:
        fail('%s: table.cells: expected one <thead> row of <th>s, found %r'
             % (what, t['head']))
        return None
    cols = t['head'][0]
    unknown = [c for c in cols if c not in header]
    if unknown:
        fail('%s: table.cells header %r are not runs.csv columns (expected '
             'names among %s)' % (what, unknown, ', '.join(header)))
    dup = sorted({c for c in cols if cols.count(c) > 1})
    if dup:
        fail('%s: table.cells shows columns %r twice' % (what, dup))
    missing = [c for c in REQUIRED_COLUMNS if c not in cols]
    if missing:
        fail('%s: table.cells lacks the columns %r (it has %r)'
             % (what, missing, cols))
    by_cell = {r['cell']: r for r in rows}
    seen = {}
    for cell, tds in t['rows']:
        seen[cell] = seen.get(cell, 0) + 1
        if cell not in by_cell:
            fail('%s: table.cells has <tr data-cell="%s">, which is no '
                 'runs.csv cell (those are %s)'
                 % (what, cell, ', '.join(by_cell)))
            continue
        if len(tds) != len(cols):
            fail('%s: <tr data-cell="%s"> has %d <td>s, the header %d'
                 % (what, cell, len(tds), len(cols)))
        for c, v in zip(cols, tds):
            if c in by_cell[cell] and v != by_cell[cell][c]:
                fail('%s: cell %s, column %s: expected %r (runs.csv), found '
                     '%r' % (what, cell, c, by_cell[cell][c], v))
    for cell in by_cell:
        if seen.get(cell, 0) != 1:
            fail('%s: expected one <tr data-cell="%s"> (runs.csv row), found '
                 '%d' % (what, cell, seen.get(cell, 0)))
    return cols


def md_cells(line):
    """A Markdown table row's cells, '\\|' and other escapes undone."""
    s = line.strip()
    if s.startswith('|'):
        s = s[1:]
    if s.endswith('|') and not s.endswith('\\|'):
        s = s[:-1]
    cells = re.split(r'(?<!\\)\|', s)
    return [re.sub(r'\\([!-/:-@\[-`{-~])', r'\1', c.strip()) for c in cells]


def check_summary(report_dir, cols, rows):
    """summary.md's table of cells: the same columns and fields."""
    path = os.path.join(report_dir, 'summary.md')
    lines = open(path, encoding='utf-8', errors='replace').read().splitlines()
    for i, l in enumerate(lines):
        if l.lstrip().startswith('|') and md_cells(l) == cols:
            break
    else:
        fail('summary.md: expected a table whose header row is the cells '
             'table\'s %r; its table header rows are %r'
             % (cols, [md_cells(l) for l, n in zip(lines, lines[1:])
                       if l.lstrip().startswith('|') and
                       re.fullmatch(r'[\s|:-]*---[\s|:-]*', n)]))
        return
    body = []
    for l in lines[i + 2:]:
        if not l.lstrip().startswith('|'):
            break
        body.append(md_cells(l))
    if len(body) != len(rows):
        fail('summary.md: expected the cells table to have %d rows (runs.csv), '
             'found %d' % (len(rows), len(body)))
    for r, got in zip(rows, body):
        want = [r.get(c, '') for c in cols]
        if len(got) != len(want):
            fail('summary.md: the row of cell %s has %d fields, the header %d'
                 % (r['cell'], len(got), len(want)))
            continue
        for c, w, g in zip(cols, want, got):
            if w != g:
                fail('summary.md: cell %s, column %s: expected %r (runs.csv), '
                     'found %r' % (r['cell'], c, w, g))


IMG_CHECK = '''
<script>
/* test_report_html.py: did every image load? */
(function () {
  var imgs = document.images;
  for (var i = 0; i < imgs.length; i++)
    if (imgs[i].loading === 'lazy') imgs[i].loading = 'eager';
  window.addEventListener('load', function () {
    var out = [];
    for (var i = 0; i < imgs.length; i++)
      out.push({src: imgs[i].getAttribute('src'), complete: imgs[i].complete,
                naturalWidth: imgs[i].naturalWidth});
    var pre = document.createElement('pre');
    pre.id = '%s';
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  });
})();
</script>
''' % CHECK_ID


def check_page(run_dir, chromium, scratch, header, rows, gnuplot,
               sheets=True):
    """Every check of report/index.html and summary.md."""
    report = os.path.join(run_dir, 'report')
    index = os.path.join(report, 'index.html')
    for f in (index, os.path.join(report, 'summary.md')):
        if not os.path.isfile(f) or os.path.getsize(f) == 0:
            fatal('expected %s to be written (a non-empty file); %s'
                  % (f, 'it is empty' if os.path.isfile(f) else 'it is not '
                     'there; report/ holds %r' % (
                         sorted(os.listdir(report)) if os.path.isdir(report)
                         else 'nothing: no report/')))
    page = open(index, encoding='utf-8', errors='replace').read()
    imgs = check_static(report, page, gnuplot, sheets)

    dom, console = chromium_dump(chromium, index, scratch)
    if console:
        fail('Chromium printed %d console message(s) loading index.html '
             '(expected none):\n%s' % (len(console), show('\n'.join(console))))
    cols = check_cells(dom, header, rows, 'index.html')
    if cols:
        check_summary(report, cols, rows)

    # The same page, with a script that writes into it whether every image
    # loaded, in report/ so that its relative paths are the same.
    check = os.path.join(report, 'index.check.html')
    m = list(re.finditer(r'</body\s*>', page, re.I))
    at = m[-1].start() if m else len(page)
    with open(check, 'w', encoding='utf-8') as f:
        f.write(page[:at] + IMG_CHECK + page[at:])
    try:
        dom2, _ = chromium_dump(chromium, check, scratch)
    finally:
        os.unlink(check)
    p = CellsTable()
    p.feed(dom2)
    if CHECK_ID not in p.pre:
        fail('the image check did not run: no <pre id="%s"> in the DOM of '
             'index.check.html (the page\'s load event did not come within '
             'Chromium\'s 5 s of virtual time?)' % CHECK_ID)
        return
    result = json.loads(p.pre[CHECK_ID])
    if len(result) != len(imgs):
        fail('Chromium saw %d images, index.html has %d <img>s'
             % (len(result), len(imgs)))
    for im in result:
        if not im['complete'] or im['naturalWidth'] <= 0:
            fail('image %r did not load in Chromium (expected complete and '
                 'naturalWidth > 0, found complete=%s naturalWidth=%s)'
                 % (im['src'], im['complete'], im['naturalWidth']))
    print('  %d images checked, %d table columns checked against %d runs.csv '
          'rows' % (len(result), len(cols or []), len(rows)), flush=True)


def says_gnuplot_missing(text):
    """Whether text says gnuplot was not found and the plots were skipped
    (within 200 characters of a 'gnuplot')."""
    text = re.sub(r'\s+', ' ', text).lower()
    for m in re.finditer('gnuplot', text):
        around = text[max(0, m.start() - 200):m.end() + 200]
        if 'not found' in around and 'skip' in around:
            return True
    return False


class PageText(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.parts, self.skip = [], 0

    def handle_starttag(self, tag, attrs):
        self.skip += tag in ('script', 'style', 'head')

    def handle_endtag(self, tag):
        self.skip -= tag in ('script', 'style', 'head')

    def handle_data(self, data):
        if self.skip <= 0:
            self.parts.append(data)


def page_says_gnuplot_missing(run_dir):
    p = PageText()
    p.feed(open(os.path.join(run_dir, 'report', 'index.html'),
                encoding='utf-8', errors='replace').read())
    text = ' '.join(p.parts)
    if not says_gnuplot_missing(text):
        near = [text[max(0, m.start() - 100):m.end() + 100]
                for m in re.finditer('gnuplot', text, re.I)]
        fail('index.html made without gnuplot: expected it to say that '
             'gnuplot was not found and the plots were skipped; what it says '
             'around "gnuplot": %r' % (near or 'nothing: no "gnuplot" at all'))


def path_without_gnuplot(scratch):
    """A PATH of one directory: links to every program of ours but gnuplot."""
    d = os.path.join(scratch, 'bin-no-gnuplot')
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for p in os.environ.get('PATH', '').split(os.pathsep):
        try:
            entries = list(os.scandir(p))
        except OSError:
            continue
        for e in entries:
            link = os.path.join(d, e.name)
            if e.name.startswith('gnuplot') or os.path.lexists(link):
                continue
            if e.is_file() and os.access(e.path, os.X_OK):
                os.symlink(os.path.abspath(e.path), link)
    return d


def check_ratios(run_dir, rows, reps):
    """ratios.csv beside runs.csv, and what the page says of ratios."""
    path = os.path.join(run_dir, 'ratios.csv')
    try:
        with open(path, newline='', encoding='utf-8') as f:
            got = list(csv.DictReader(f))
    except OSError as e:
        fail('the report did not write %s: %s' % (path, e))
        return
    cells = [r.get('cell') for r in got]
    want = [r['cell'] for r in rows]
    if cells != want:
        fail('%s: expected one row per runs.csv row in its order, cells %r; '
             'found %r' % (path, want, cells))
    p = PageText()
    p.feed(open(os.path.join(run_dir, 'report', 'index.html'),
                encoding='utf-8', errors='replace').read())
    text = re.sub(r'\s+', ' ', ' '.join(p.parts))
    if 'signed-rank' not in text or '95%' not in text:
        fail('index.html: expected it to say how a ratio and its 95% '
             'interval are computed (the signed-rank interval over rounds)')
    missing = 'no reps.csv' in text
    if reps and missing:
        fail('index.html says the run has no reps.csv, but %s is there'
             % os.path.join(run_dir, 'reps.csv'))
    if not reps and not missing:
        fail('index.html of a run without reps.csv: expected it to say '
             '"no reps.csv"')


# --- the test ---------------------------------------------------------------

def main_test(nprbench, scratch):
    t0 = time.monotonic()
    chromium = find_chromium()
    if not shutil.which('gnuplot'):
        fatal('gnuplot is not on PATH: run harness/setup.sh, which installs '
              'the Debian package gnuplot-nox')
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    run_dir = os.path.join(scratch, 'run')
    argv = [nprbench, 'run', '--out', run_dir]
    for s in SPECS:
        argv += ['-b', s]
    rc, out, err = run_cmd(argv, 300)
    if rc != 0:
        fatal('nprbench run: expected exit status 0, found %d' % rc)
    header, rows = read_runs_csv(run_dir)
    if len(rows) != NCELLS:
        fatal('runs.csv: expected %d rows, found %d' % (NCELLS, len(rows)))

    # What the run wrote by itself.
    print('--- the report `nprbench run` wrote', flush=True)
    check_page(run_dir, chromium, scratch, header, rows, True)

    # Again, by the command.
    print('--- nprbench report', flush=True)
    index = os.path.join(run_dir, 'report', 'index.html')
    before = os.stat(index).st_mtime_ns
    rc, out, err = run_cmd([nprbench, 'report', run_dir], 120)
    if rc != 0:
        fatal('nprbench report %s: expected exit status 0, found %d'
              % (run_dir, rc))
    if says_gnuplot_missing(err):
        fail('nprbench report says gnuplot is missing, but it is on PATH '
             '(%s)' % shutil.which('gnuplot'))
    if os.stat(index).st_mtime_ns == before:
        fail('nprbench report exited 0 but did not write %s again' % index)
    check_page(run_dir, chromium, scratch, header, rows, True)

    # Without gnuplot: the page and tables all the same, and it says why
    # there are no plots.
    print('--- nprbench report with no gnuplot on PATH', flush=True)
    shutil.rmtree(os.path.join(run_dir, 'report'))
    env = dict(os.environ, PATH=path_without_gnuplot(scratch))
    rc, out, err = run_cmd([nprbench, 'report', run_dir], 120, env=env)
    if rc != 0:
        fatal('nprbench report with no gnuplot on PATH: expected exit status '
              '0 (the plots skipped), found %d' % rc)
    if not says_gnuplot_missing(err):
        fail('nprbench report with no gnuplot on PATH: expected its stderr to '
             'say that gnuplot was not found and the plots were skipped; it '
             'said:\n%s' % show(err or '(nothing)'))
    check_page(run_dir, chromium, scratch, header, rows, False)
    page_says_gnuplot_missing(run_dir)

    # Ratios: ratios.csv and the page's account of them; then a copy of
    # the run as an older nprbench left it, without reps.csv.
    print('--- ratios, with and without reps.csv', flush=True)
    if not os.path.isfile(os.path.join(run_dir, 'reps.csv')):
        fail('nprbench run wrote no reps.csv in %s' % run_dir)
    check_ratios(run_dir, rows, True)
    old = os.path.join(scratch, 'run-without-reps')
    shutil.copytree(run_dir, old, ignore=shutil.ignore_patterns(
        'report', 'reps.csv', 'ratios.csv'))
    rc, out, err = run_cmd([nprbench, 'report', old], 120)
    if rc != 0:
        fatal('nprbench report on a run without reps.csv: expected exit '
              'status 0, found %d' % rc)
    check_ratios(old, rows, False)
    print('took %.1f s' % (time.monotonic() - t0))


def main(argv):
    try:
        if len(argv) >= 2 and argv[0] == '--check':
            run_dir = argv[1]
            run_dir = os.path.abspath(run_dir)
            scratch = os.path.join(run_dir, 'check-scratch')
            os.makedirs(scratch, exist_ok=True)
            header, rows = read_runs_csv(run_dir)
            no_gp = '--no-gnuplot' in argv[2:]
            check_page(run_dir, find_chromium(), scratch, header, rows,
                       not no_gp, sheets=False)
            if no_gp:
                page_says_gnuplot_missing(run_dir)
            shutil.rmtree(scratch, ignore_errors=True)
        elif len(argv) == 2:
            main_test(os.path.abspath(argv[0]), os.path.abspath(argv[1]))
        else:
            print(__doc__, file=sys.stderr)
            return 2
    except Failed:
        pass
    if failures:
        print('\n%d check(s) failed:' % len(failures))
        for f in failures:
            print('- ' + f.splitlines()[0])
        return 1
    print('all checks passed')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
