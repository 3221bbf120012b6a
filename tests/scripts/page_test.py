#!/usr/bin/python3
"""A sweep's index.html, opened in headless Chromium (issue 17).

Usage: /usr/bin/python3 tests/scripts/page_test.py PLATOON_BINARY [--published DIR] [--keep DIR]

Runs a small sweep with the real binary in a temporary folder (a scrubbed environment: PATH, HOME
and MPLCONFIGDIR only) whose contrast compares two jobs that differ in nine fields, then checks:

  static     index.html has no <script>, no <iframe>, no external URL (http:, https:, //, file:)
             and every src and href (but #anchors) is a relative path to a file in the folder;
             it shows every figures/*.png once; it has the sections figures, table (headed by
             units from the dictionary: "m/s²"), contrasts (a verdict cell each) and provenance
  bounded    every PNG of the sweep is at most 2400 px wide and 4000 px high (a contrast title
             naming every differing field once made one 3575 px wide)
  chromium   Debian's chromium (chromedriver, python3-selenium) opens the page: every <img> is
             complete with naturalWidth > 0 and a rendered width > 0; a screenshot of the whole
             page (1280 px wide) is a PNG of at least 1280 x 1000 px and 40 kB (a blank page
             compresses to a few kB); the same checker reports a page with a missing image as
             broken (so it can fail)
  published  every results/published/<sweep>/index.html (--published, the checkout's by default):
             the static checks above (but the contrasts section, where there are no contrasts)
             and every image loaded in Chromium
  no matplotlib  the same sweep with matplotlib hidden (PYTHONPATH to a stub that raises
             ImportError): the sweep exits 0 with a warning, and its index.html has no image,
             says why, and renders in Chromium
  search     a small design search: its page has the setup (the fields that differ from the
             defaults, the sweep file), the probes of every bisection in order, its figure, and
             renders in Chromium (the screenshot's size is printed)

Without chromium, chromedriver or selenium it exits 77 (ctest: skipped) with a loud message; when
CI is set (as .ci/run's environment has it), that is a failure (exit 1) instead.
"""

import argparse
import html
import html.parser
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
SKIP = 77

SWEEP = {
    "name": "page",
    "base": {"coordination": "cacc", "followers": 3, "T": 20, "h": 0.01},
    "groups": [{"fields": ["d", "r", "kv", "kp", "hw", "ka", "v0", "comms.beacon",
                           "sensors.gap_noise"],
                "values": [[2, 1, 0.92, 0.03, 0.86, 0.2, 25, 0.1, 0.1],
                           [4, 2, 0.5, 0.05, 1.0, 0.3, 20, 0.2, 0.2]]}],
    "axes": [{"field": "D0", "values": [6.25, 8.25]}],
    "outputs": ["metrics_vs_D0"],
    "figures": [{"name": "beacon", "x": "comms.beacon", "facet": "D0", "log": ["x"]}],
    "contrasts": [{"name": "every_field_differs", "a": {"d": 4}, "b": {"d": 2},
                   "margin": {"p_collision": 0.05}}],
    "samples": 48,
    "seed": 5,
}


SEARCH = {
    "name": "page",
    "description": "the smallest spacing d with P <= 0.2, for r = 1 and 2 at two decelerations",
    "base": {"coordination": "cacc", "followers": 3, "T": 20, "h": 0.01, "comms": {"beacon": 0.1}},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [6.25, 8.25]}],
    "search": [{"field": "d", "values": [0.5, 1, 2, 3, 4, 6, 8, 12, 16, 24], "want": "smallest",
                "threshold": {"at_most": 0.2, "max_samples": 2000}}],
    "seed": 5,
}


class Failed(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failed(what)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    check(head[:8] == b"\x89PNG\r\n\x1a\n", "%s is not a PNG" % path)
    return struct.unpack(">II", head[16:24])


def run_sweep(binary, work, env_extra=None, sweep=SWEEP):
    home = os.path.join(work, "home")
    os.makedirs(home, exist_ok=True)
    env = {"PATH": "/usr/bin:/bin", "HOME": home, "MPLCONFIGDIR": os.path.join(home, "mpl")}
    env.update(env_extra or {})
    with open(os.path.join(work, "page.json"), "w") as f:
        json.dump(sweep, f)
    p = subprocess.run([binary, "sweep", "page.json", "--results", "out"], cwd=work, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    check(p.returncode == 0, "the sweep failed (%d):\n%s" % (p.returncode, p.stdout))
    return os.path.join(work, "out", "page"), p.stdout


class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.refs, self.ids, self.imgs, self.verdicts = [], [], set(), [], 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        for key in ("src", "href"):
            if key in a:
                self.refs.append(a[key])
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "img":
            self.imgs.append(a.get("src"))
        if tag == "td" and any(v in (a.get("class") or "") for v in
                               ("equivalent", "a_lower", "a_higher", "inconclusive")):
            self.verdicts += 1


def check_static(sweep_dir, want_figures, sweep=True):
    text = open(os.path.join(sweep_dir, "index.html"), encoding="utf-8").read()
    page = Links()
    page.feed(text)
    check("script" not in page.tags and "iframe" not in page.tags, "the page has a script or frame")
    for ref in page.refs:
        check(not ref.startswith(("http:", "https:", "//", "file:", "/")),
              "external or absolute link %r" % ref)
        if not ref.startswith("#"):
            check(os.path.isfile(os.path.join(sweep_dir, ref)), "link %r: no such file" % ref)
    check("http://" not in text and "https://" not in text, "an external URL in the page")
    pngs = sorted("figures/" + f for f in os.listdir(os.path.join(sweep_dir, "figures"))
                  if f.endswith(".png")) if os.path.isdir(os.path.join(sweep_dir, "figures")) else []
    check(sorted(page.imgs) == pngs, "images %s, figures/ has %s" % (page.imgs, pngs))
    check(bool(pngs) == want_figures, "figures %s, expected %s" % (pngs, want_figures))
    for section in ("figures", "table", "provenance", "files"):
        check(section in page.ids, "%s: no section #%s" % (sweep_dir, section))
    has_contrasts = os.path.exists(os.path.join(sweep_dir, "contrasts.csv"))
    check(("contrasts" in page.ids) == has_contrasts, "%s: the contrasts section" % sweep_dir)
    if sweep:
        check("m/s\u00b2" in text, "no unit m/s² in the table's header")
    if has_contrasts:
        check(page.verdicts > 0, "%s: no verdict cell in the contrasts" % sweep_dir)
    return len(pngs)


def check_bounded(sweep_dir):
    widest = (0, 0, "")
    for f in sorted(os.listdir(os.path.join(sweep_dir, "figures"))):
        if f.endswith(".png"):
            w, h = png_size(os.path.join(sweep_dir, "figures", f))
            check(w <= 2400 and h <= 4000, "figures/%s is %d x %d px (at most 2400 x 4000)" % (f, w, h))
            widest = max(widest, (w, h, f))
    return widest


def browser():
    """A headless Chromium through chromedriver, or None (with the reason) when absent."""
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not os.path.exists(p)]
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        missing.append("python3-selenium")
    if missing:
        return None, "missing: %s (scripts/install_deps.sh --with-pages)" % ", ".join(missing)
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--hide-scrollbars", "--window-size=1280,1000"):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts), ""


IMAGES_JS = """return Array.from(document.images).map(i =>
  [i.getAttribute('src'), i.complete, i.naturalWidth, i.getBoundingClientRect().width]);"""


def broken_images(driver, path):
    """[src] of the images on the page at `path` that did not load or are not rendered."""
    driver.get("file://" + os.path.abspath(path))
    deadline = time.time() + 30
    while time.time() < deadline and not driver.execute_script(
            "return Array.from(document.images).every(i => i.complete)"):
        time.sleep(0.1)
    return [src for src, done, nw, w in driver.execute_script(IMAGES_JS)
            if not (done and nw > 0 and w > 0)], len(driver.execute_script(IMAGES_JS))


def screenshot(driver, out_png):
    driver.set_window_size(1280, 1000)  # scrollHeight is at least the window's height
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.set_window_size(1280, min(max(1000, height), 16000))
    driver.save_screenshot(out_png)
    w, h = png_size(out_png)
    size = os.path.getsize(out_png)
    check(w >= 1280 and h >= 1000 and size >= 40000,
          "screenshot %s: %d x %d px, %d bytes (a page that did not render?)" % (out_png, w, h, size))
    return w, h, size


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("platoon")
    ap.add_argument("--keep", help="copy the sweep folders and screenshots here")
    ap.add_argument("--published", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                        "..", "..", "results", "published"))
    args = ap.parse_args(argv)
    published = sorted(os.path.join(args.published, d) for d in os.listdir(args.published)
                       if os.path.isdir(os.path.join(args.published, d)))
    binary = os.path.abspath(args.platoon)
    tmp = tempfile.mkdtemp(prefix="platoon-page-test.")
    driver = None
    try:
        t0 = time.time()
        sweep_dir, _ = run_sweep(binary, os.path.join(tmp, "with"))
        t_sweep = time.time() - t0
        n = check_static(sweep_dir, True)
        w, h, f = check_bounded(sweep_dir)
        print("page_test: %d figures, the widest %s (%d x %d px); static checks pass" % (n, f, w, h))

        stub = os.path.join(tmp, "stub", "matplotlib")
        os.makedirs(stub)
        with open(os.path.join(stub, "__init__.py"), "w") as fh:
            fh.write('raise ImportError("hidden by page_test.py")\n')
        bare_dir, log = run_sweep(binary, os.path.join(tmp, "without"),
                                  {"PYTHONPATH": os.path.dirname(stub)})
        check("matplotlib not found" in log, "no warning about matplotlib:\n" + log)
        check_static(bare_dir, False)
        check("No figures" in open(os.path.join(bare_dir, "index.html")).read(),
              "the page without figures does not say why")
        print("page_test: without matplotlib the sweep warns and writes a page without images")
        search_dir, _ = run_sweep(binary, os.path.join(tmp, "search"), sweep=SEARCH)
        search_text = open(os.path.join(search_dir, "index.html"), encoding="utf-8").read()
        check_static(search_dir, True, sweep=False)
        for what in ('id="setup"', 'id="probes"', html.escape(SEARCH["description"]), "comms.beacon",
                     'href="sweep.json"', "probes, in order: d"):
            check(what in search_text, "the search's page lacks %r" % what)
        probes = sum(1 for _ in open(os.path.join(search_dir, "probes.csv"))) - 1
        check(search_text.count('<span class="') >= probes, "the page does not list every probe")
        print("page_test: the search's page lists its %d probes and its setup" % probes)
        published_images = 0
        for d in published:
            check(os.path.exists(os.path.join(d, "index.html")), "%s has no index.html" % d)
            published_images += check_static(d, True, sweep=False)
        print("page_test: %d published pages, %d images, static checks pass"
              % (len(published), published_images))

        t1 = time.time()
        driver, why = browser()
        if driver is None:
            msg = "page_test: CHROMIUM NOT AVAILABLE, the browser checks did not run: " + why
            print(("!" * 100 + "\n") * 2 + msg + "\n" + ("!" * 100 + "\n") * 2, file=sys.stderr)
            return 1 if os.environ.get("CI") else SKIP
        broken, count = broken_images(driver, os.path.join(sweep_dir, "index.html"))
        check(not broken and count == n, "in Chromium %d of %d images, broken: %s" % (count, n, broken))
        shot = screenshot(driver, os.path.join(tmp, "with.png"))
        broken, count = broken_images(driver, os.path.join(bare_dir, "index.html"))
        check(count == 0, "the page without matplotlib shows %d images" % count)
        shot_bare = screenshot(driver, os.path.join(tmp, "without.png"))
        broken, count = broken_images(driver, os.path.join(search_dir, "index.html"))
        check(not broken and count >= 1, "the search's page in Chromium: %d images, broken %s"
              % (count, broken))
        shot_search = screenshot(driver, os.path.join(tmp, "search.png"))
        print("page_test: the search's page with its probes: screenshot %d x %d px, %d bytes"
              % shot_search)
        # The checker itself: a page whose image is missing must be reported.
        with open(os.path.join(sweep_dir, "broken.html"), "w") as fh:
            fh.write('<!DOCTYPE html><html><body><img src="figures/none.png" alt="x"></body></html>')
        broken, _ = broken_images(driver, os.path.join(sweep_dir, "broken.html"))
        os.remove(os.path.join(sweep_dir, "broken.html"))
        check(broken == ["figures/none.png"], "the checker missed a broken image: %s" % broken)
        for d in published:
            broken, count = broken_images(driver, os.path.join(d, "index.html"))
            check(not broken and count > 0, "%s in Chromium: %d images, broken %s" % (d, count, broken))
        print("page_test: Chromium loaded every image of the %d published pages" % len(published))
        print("page_test: Chromium loaded all %d images; screenshot %d x %d px, %d bytes (without "
              "matplotlib: %d x %d px, %d bytes); sweep %.1f s, browser checks %.1f s"
              % ((n,) + shot + shot_bare + (t_sweep, time.time() - t1)))
        if args.keep:
            os.makedirs(args.keep, exist_ok=True)
            for name in ("with", "without", "search"):
                shutil.copytree(os.path.join(tmp, name, "out", "page"), os.path.join(args.keep, name),
                                dirs_exist_ok=True)
                shutil.copy(os.path.join(tmp, name + ".png"), args.keep)
        return 0
    except Failed as e:
        print("page_test: FAIL: %s" % e, file=sys.stderr)
        return 1
    finally:
        if driver is not None:
            driver.quit()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
