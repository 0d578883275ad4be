#!/usr/bin/env python3
"""Open a `magnav report` page in headless Chromium, with no network, and hold it to its runs' files.

  check_report_in_browser.py PAGE.html --run DIR [--run DIR ...] [--comparison DIR]
                             [--limits LIMITS.json] [--screenshots PREFIX]

Each --run is a run's folder (metrics.json, and the SVG figures it has), in the page's
order; --comparison the folder of several logs analysed together (its comparison-*.svg). Through chromedriver (WebDriver over HTTP, standard library only) it checks:
  - nothing was fetched but the page itself: no request in Chromium's network log, and no
    script, stylesheet, font or image named from outside the file;
  - every figure file of every run folder is on the page, drawn at a non-zero size and at its
    own aspect, at desktop width, at phone width, in print and with JavaScript off;
  - every number a table shows with a data-path equals that run's metrics.json to the digits shown;
  - with --limits, each limit shows as failing exactly when the metrics break it (evaluated
    here, independently of magnav);
  - at phone width (390 px) and in print (A4) nothing overflows the page sideways.
Exit 0 when all hold, 1 with one line per failure, 77 when Chromium or chromedriver is missing.
"""
import argparse
import base64
import json
import math
import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
PHONE_PX, DESKTOP_PX, A4_PRINT_PX = 390, 1280, 718  # A4 less 10 mm margins, at 96 px per inch


class Driver:
    """A chromedriver process and one headless Chromium session, spoken to over its HTTP API."""

    def __init__(self):
        sock = socket.socket()
        sock.bind(("127.0.0.1", 0))
        self.port = sock.getsockname()[1]
        sock.close()
        self.proc = subprocess.Popen([DRIVER, f"--port={self.port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(200):
            try:
                self.call("GET", "/status")
                break
            except OSError:
                time.sleep(0.05)
        args = ["--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--disable-extensions",
                # No network: every name resolves to nothing and every connection goes to a closed port.
                "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync"]
        caps = {"capabilities": {"alwaysMatch": {"goog:chromeOptions": {"binary": CHROMIUM, "args": args},
                                                 "goog:loggingPrefs": {"performance": "ALL"}}}}
        self.sid = self.call("POST", "/session", caps)["sessionId"]

    def call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", method=method, data=data,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=120) as r:
            return json.load(r)["value"]

    def session(self, method, path, body=None):
        return self.call(method, f"/session/{self.sid}{path}", body)

    def cdp(self, cmd, params=None):
        return self.session("POST", "/goog/cdp/execute", {"cmd": cmd, "params": params or {}})

    def js(self, script):
        return self.session("POST", "/execute/sync", {"script": script, "args": []})

    def open(self, url, width, media="screen", scripts=True):
        self.cdp("Emulation.setDeviceMetricsOverride", {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": width < 600})
        self.cdp("Emulation.setEmulatedMedia", {"media": media})
        self.cdp("Emulation.setScriptExecutionDisabled", {"value": not scripts})
        self.session("POST", "/url", {"url": url})

    def requests(self):
        urls = []
        for entry in self.session("POST", "/se/log", {"type": "performance"}):
            msg = json.loads(entry["message"])["message"]
            if msg["method"] == "Network.requestWillBeSent":
                urls.append(msg["params"]["request"]["url"])
        return urls

    def screenshot(self, path, width):
        height = self.js("return document.documentElement.scrollHeight")
        shot = self.cdp("Page.captureScreenshot", {"captureBeyondViewport": True,
                                                   "clip": {"x": 0, "y": 0, "width": width, "height": min(height, 16000), "scale": 1}})
        with open(path, "wb") as f:
            f.write(base64.b64decode(shot["data"]))

    def close(self):
        try:
            self.session("DELETE", "")
        finally:
            self.proc.terminate()
            self.proc.wait()


# What the page shows, read in the browser: every figure's size and aspect, every cell
# with a data-path, every check row, and how wide the page and its tables are.
PROBE = r"""
const out = {figures: [], cells: [], checks: [], width: document.documentElement.scrollWidth, view: document.documentElement.clientWidth, tables: []};
document.querySelectorAll('figure').forEach(f => {
  const svg = f.querySelector('svg'), vb = svg && svg.viewBox.baseVal, r = svg && svg.getBoundingClientRect();
  out.figures.push({id: f.id, svg: !!svg, w: r ? r.width : 0, h: r ? r.height : 0, vw: vb ? vb.width : 0, vh: vb ? vb.height : 0});
});
document.querySelectorAll('[data-path]').forEach(e => {
  if (e.matches('tr')) return;
  const sec = e.closest('section.run');
  out.cells.push({path: e.dataset.path, text: e.textContent, run: e.dataset.run !== undefined ? Number(e.dataset.run) : null,
                  section: sec ? sec.id : null});
});
document.querySelectorAll('tr.check').forEach(tr => {
  const sec = tr.closest('section.run');
  out.checks.push({path: tr.dataset.path, text: tr.textContent, cls: tr.className, color: getComputedStyle(tr.cells[tr.cells.length - 1]).color,
                   section: sec ? sec.id : null});
});
document.querySelectorAll('table').forEach(t => out.tables.push({right: t.getBoundingClientRect().right, cls: t.className,
  box: (t.closest('.scroll') || t).getBoundingClientRect().right}));
out.sections = Array.from(document.querySelectorAll('section.run')).map(s => s.id);
return out;
"""

NUMBER = re.compile(r"[-+]?\d+(?:\.(\d+))?(?:e([-+]?\d+))?")


def at_path(doc, path):
    for key in path.split("."):
        if isinstance(doc, list):
            doc = doc[int(key)]
        elif isinstance(doc, dict) and key in doc:
            doc = doc[key]
        else:
            raise KeyError(path)
    return doc


def shown_matches(text, value):
    """The first number in the text equals value to the digits shown; a dash stands for null."""
    if value is None:
        return text.strip().startswith("—")
    m = NUMBER.search(text.replace("±", "").replace("−", "-"))
    if not m or isinstance(value, (str, bool)):
        return False
    decimals = len(m.group(1) or "")
    exponent = int(m.group(2) or 0)
    half_step = 0.5 * 10.0 ** (exponent - decimals)
    return abs(float(m.group(0)) - float(value)) <= half_step * (1 + 1e-9) + 1e-12


def limit_fails(metrics, limit):
    """A limit of magnav's limits file, evaluated here on its own: does the run break it?"""
    try:
        v = at_path(metrics, limit["path"].lstrip("/").replace("/", "."))
    except KeyError:
        return True
    if "equals" in limit and v != limit["equals"]:
        return True
    for bound, broken in (("min", lambda x, b: x < b), ("max", lambda x, b: x > b)):
        if bound in limit and (not isinstance(v, (int, float)) or isinstance(v, bool) or broken(v, limit[bound])):
            return True
    return False


def check_static(html, problems):
    # A namespace URI (xmlns="http://www.w3.org/2000/svg") names, it fetches nothing.
    for pattern, what in ((r'<(?:script|img|iframe|source|video|audio|embed)\b[^>]*\ssrc="(?!data:)[a-z]+://', "an element loads a URL"),
                          (r"<link\b", "a <link> (stylesheet or font)"), (r"@import", "a CSS @import"),
                          (r"url\(\s*['\"]?(?!data:|#)", "a CSS url()")):
        if re.search(pattern, html, re.I):
            problems.append(f"the page is not self-contained: {what}")


def run_figures(run_dir):
    return sorted(f[:-4] for f in os.listdir(run_dir) if f.endswith(".svg") and not f.startswith("comparison-"))


def check_layout(probe, where, problems, tables_fit):
    """Nothing wider than the page. On a screen a wide table may scroll inside its own box;
    on paper (tables_fit) every table must fit the page."""
    if probe["width"] > probe["view"] + 0.5:
        problems.append(f"{where}: the page is {probe['width']} px wide in a {probe['view']} px view (overflows sideways)")
    for t in probe["tables"]:
        right = t["right"] if tables_fit else t["box"]
        if right > probe["view"] + 0.5:
            problems.append(f"{where}: a {t['cls']} table ends at {right:.0f} px, past the {probe['view']} px page")
    for f in probe["figures"]:
        if not f["svg"]:
            continue
        if f["w"] <= 0 or f["h"] <= 0:
            problems.append(f"{where}: figure {f['id']} is drawn {f['w']:.0f} x {f['h']:.0f} px")
        elif f["vw"] > 0 and abs(f["w"] / f["h"] - f["vw"] / f["vh"]) > 0.01 * f["vw"] / f["vh"]:
            problems.append(f"{where}: figure {f['id']} is drawn at aspect {f['w'] / f['h']:.3f}, its own is {f['vw'] / f['vh']:.3f}")


def check_page(page, run_dirs, limits, shots, comparison=None):
    problems = []
    with open(page, encoding="utf-8") as f:
        html = f.read()
    check_static(html, problems)
    metrics = [json.load(open(os.path.join(d, "metrics.json"), encoding="utf-8")) for d in run_dirs]
    url = "file://" + os.path.abspath(page)
    drv = Driver()
    try:
        drv.open(url, DESKTOP_PX)
        probe = drv.js(PROBE)
        fetched = [u for u in drv.requests() if u != url and not u.startswith("data:")]
        for u in fetched:
            problems.append(f"fetched from outside the file: {u}")
        if shots:
            drv.screenshot(shots + "-desktop.png", DESKTOP_PX)
        check_layout(probe, "desktop", problems, False)
        sections = probe["sections"]
        if len(sections) != len(run_dirs):
            problems.append(f"{len(sections)} run sections on the page for {len(run_dirs)} run folders")
        # Every figure file of every run is on the page, in its run's section.
        present = {f["id"] for f in probe["figures"] if f["svg"] and f["w"] > 0}
        for i, d in enumerate(run_dirs[: len(sections)]):
            for fig in run_figures(d):
                if f"{sections[i]}-{fig}" not in present:
                    problems.append(f"{d}/{fig}.svg is not drawn on the page (no figure #{sections[i]}-{fig})")
        if comparison:
            for f in sorted(os.listdir(comparison)):
                if f.startswith("comparison-") and f.endswith(".svg") and f[:-4] not in present:
                    problems.append(f"{comparison}/{f} is not drawn on the page (no figure #{f[:-4]})")
        # Every number shown with its path equals its run's metrics.json.
        checked = 0
        for c in probe["cells"]:
            if c["section"] in sections:
                run = sections.index(c["section"])
            elif c["run"] is not None:
                run = c["run"]
            else:
                problems.append(f"cell {c['path']} ('{c['text']}') belongs to no run")
                continue
            try:
                value = at_path(metrics[run], c["path"])
            except (KeyError, IndexError, ValueError):
                problems.append(f"cell {c['path']} ('{c['text']}'): {run_dirs[run]}/metrics.json has no such figure")
                continue
            if not shown_matches(c["text"], value):
                problems.append(f"cell {c['path']} shows '{c['text'].strip()}', {run_dirs[run]}/metrics.json has {value}")
            checked += 1
        if checked < 20 * len(run_dirs):
            problems.append(f"only {checked} numbers on the page tied to metrics.json")
        # Each limit shows as failing exactly when the run breaks it.
        if limits:
            with open(limits, encoding="utf-8") as f:
                declared = json.load(f)["limits"]
            for i, sec in enumerate(sections):
                rows = {r["path"]: r for r in probe["checks"] if r["section"] == sec}
                for lim in declared:
                    row = rows.get(lim["path"])
                    if row is None:
                        problems.append(f"{sec}: no check row for limit {lim['path']}")
                        continue
                    fails = limit_fails(metrics[i], lim)
                    mark, cls = ("✗", "fail") if fails else ("✓", "pass")
                    if mark not in row["text"] or cls not in row["cls"].split():
                        problems.append(f"{sec}: limit {lim['path']} should show as {cls}ing; the page shows '{row['text'].strip()}'")
            colours = {r["color"] for r in probe["checks"] if "fail" in r["cls"].split()} & {
                r["color"] for r in probe["checks"] if "pass" in r["cls"].split()}
            if colours:
                problems.append("a failing check is drawn in the same colour as a passing one")
        # Phone width, print, and no JavaScript: the same figures, nothing wider than the page.
        for where, width, media, scripts in (("phone", PHONE_PX, "screen", True), ("print", A4_PRINT_PX, "print", True),
                                             ("no JavaScript", PHONE_PX, "screen", False)):
            drv.open(url, width, media, scripts)
            p = drv.js(PROBE)
            if p["view"] != width:
                problems.append(f"{where}: the page was laid out {p['view']} px wide, not {width} px")
            check_layout(p, where, problems, media == "print")
            drawn = sum(1 for f in p["figures"] if f["svg"] and f["w"] > 0)
            if drawn != len(present):
                problems.append(f"{where}: {drawn} figures drawn, {len(present)} at desktop width")
            if shots and where == "phone":
                drv.screenshot(shots + "-phone.png", PHONE_PX)
        for u in drv.requests():
            if u != url and not u.startswith("data:"):
                problems.append(f"fetched from outside the file: {u}")
    finally:
        drv.close()
    return problems, checked, len(present)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("page")
    ap.add_argument("--run", action="append", required=True, help="a run's folder, in the page's order")
    ap.add_argument("--comparison", help="the folder of several logs analysed together")
    ap.add_argument("--limits")
    ap.add_argument("--screenshots", help="write PREFIX-desktop.png and PREFIX-phone.png")
    a = ap.parse_args()
    if not CHROMIUM or not DRIVER:
        print("check_report_in_browser: needs chromium and chromedriver (Debian: chromium chromium-driver; scripts/test.sh installs them)")
        return 77
    problems, numbers, figures = check_page(a.page, a.run, a.limits, a.screenshots, a.comparison)
    for p in problems:
        print(f"{a.page}: {p}")
    if problems:
        return 1
    print(f"{a.page}: {figures} figures drawn, {numbers} numbers equal to metrics.json, no fetch, no sideways overflow")
    return 0


if __name__ == "__main__":
    sys.exit(main())
