#!/usr/bin/env python3
"""`dynstab report` opened in a real browser (headless Chromium driven by playwright).

Usage: check_report_browser.py path/to/dynstab

For the Navion, the seed2-fighter, a geometry + mass input (examples/uav.avl + uav.mass) and a
record set (the Navion with examples/data/forced-pitch.csv) it writes the report and checks, in
Chromium: no console error and no page error; no request other than the file itself (no
network, no external asset); every section of the table of contents present; every figure an
<svg> with a non-empty box and exactly the number of curves it declares (polylines of three or
more points that are not grey guides); the flying-qualities levels equal those of
`dynstab modes --json` on the same input; the embedded JSON parses and names the aircraft; a
full-page screenshot is not blank; every mode's animation (script#dynstab-mode-shapes, one
div.mode-shape each) plays on load, stops when paused, advances its data-frame and data-time and
changes its canvas over 0.5 s, and shows frame 0 when printed. The file text itself must hold
no external reference (scripts inline only: no src, no URL, nothing fetched).

Chromium: Debian's `chromium` (/usr/bin/chromium, or $CHROMIUM); playwright from PyPI drives it
(`playwright install` is not needed). Exits non-zero on any failure.
"""

import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from offline_page import external_references, launch, open_offline  # noqa: E402

SECTIONS = [
    "aircraft", "derivatives", "trim", "modes", "s-plane", "bode", "responses", "gust",
    "dutch-roll", "records", "conventions", "data",
]
GUIDE_GREY = "#BEBEBE"

# (name, report arguments, modes arguments or None when there are no levels to compare)
CASES = [
    ("navion", ["navion"], ["navion"]),
    ("seed2-fighter", ["seed2-fighter", "--class", "IV", "--category", "A"],
     ["seed2-fighter", "--class", "IV", "--category", "A"]),
    ("geometry+mass", [str(ROOT / "examples/uav.avl"), "--mass", str(ROOT / "examples/uav.mass"),
                       "--speed", "20", "--class", "I", "--category", "B"], None),
    ("record set", ["navion", "--record", str(ROOT / "examples/data/forced-pitch.csv")],
     ["navion"]),
]

FAILURES = []


def fail(case, message):
    FAILURES.append(f"{case}: {message}")
    print(f"FAIL {case}: {message}")


def screenshot_is_blank(png_path):
    from PIL import Image

    img = Image.open(png_path).convert("RGB")
    img.thumbnail((400, 4000))
    pixels = list(img.get_flattened_data() if hasattr(img, 'get_flattened_data') else img.getdata())
    non_white = sum(1 for p in pixels if min(p) < 235)
    colours = len(set(p for p in pixels))
    return non_white < 0.01 * len(pixels) or colours < 20, non_white / len(pixels), colours


ANIMATIONS_JS = """() => Array.from(document.querySelectorAll('div.mode-shape')).map(el => {
    const c = el.querySelector('canvas');
    const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let i = 0; i < px.length; i += 4) { if (Math.min(px[i], px[i + 1], px[i + 2]) < 200) ink++; }
    return {mode: el.dataset.mode, index: Number(el.dataset.index), frame: Number(el.dataset.frame),
            time: Number(el.dataset.time), playing: el.dataset.playing,
            pixels: c.toDataURL(), ink: ink / (px.length / 4)};
})"""


def check_mode_animations(page, case):
    """Every mode's animation: one per mode of script#dynstab-mode-shapes, playing on load;
    pause stops it; from frame 0, playing for 0.5 s advances data-frame and data-time (the
    frame's own time) and changes the canvas pixels; the print hooks show frame 0."""
    shapes = page.evaluate(
        "JSON.parse(document.getElementById('dynstab-mode-shapes').textContent)")
    modes = page.evaluate("JSON.parse(document.getElementById('dynstab-data').textContent).modes.modes")
    if len(shapes["modes"]) != len(modes) or not modes:
        fail(case, f"{len(shapes['modes'])} mode shapes for {len(modes)} modes")
        return
    first = page.evaluate(ANIMATIONS_JS)
    if len(first) != len(modes):
        fail(case, f"{len(first)} animations on the page for {len(modes)} modes")
        return
    if any(a["playing"] != "true" for a in first):
        fail(case, f"not every animation plays on load: {[a['playing'] for a in first]}")
    # Pause every animation: its frame stays.
    page.evaluate("() => document.querySelectorAll('div.mode-shape').forEach(el => "
                  "{ if (el.dataset.playing === 'true') el.querySelector('.mode-play').click(); })")
    paused = page.evaluate(ANIMATIONS_JS)
    page.wait_for_timeout(400)
    still = page.evaluate(ANIMATIONS_JS)
    for a, b in zip(paused, still):
        if a["playing"] != "false" or a["frame"] != b["frame"] or a["pixels"] != b["pixels"]:
            fail(case, f"{a['mode']}: pause does not stop it (frame {a['frame']} → {b['frame']})")
    # From frame 0 (the scrubber), play for 0.5 s.
    page.evaluate("""() => document.querySelectorAll('div.mode-shape').forEach(el => {
        const s = el.querySelector('.mode-scrub'); s.value = '0';
        s.dispatchEvent(new Event('input')); })""")
    start = page.evaluate(ANIMATIONS_JS)
    page.evaluate("() => document.querySelectorAll('div.mode-shape .mode-play').forEach(b => b.click())")
    page.wait_for_timeout(500)
    moved = page.evaluate(ANIMATIONS_JS)
    for a, b in zip(start, moved):
        shape = shapes["modes"][a["index"]]
        if a["frame"] != 0 or a["time"] != 0:
            fail(case, f"{a['mode']}: the scrubber did not go to frame 0")
        if a["ink"] < 0.002:
            fail(case, f"{a['mode']}: frame 0 is blank ({a['ink']:.3%} ink)")
        if not (b["frame"] > a["frame"] and b["time"] > a["time"]):
            fail(case, f"{a['mode']}: did not advance in 0.5 s (frame {a['frame']} → {b['frame']})")
        if b["pixels"] == a["pixels"]:
            fail(case, f"{a['mode']}: the canvas did not change while playing")
        if abs(b["time"] - shape["time_s"][b["frame"]]) > 1e-12:
            fail(case, f"{a['mode']}: data-time {b['time']} is not frame {b['frame']}'s time")
    # Printing: frame 0 of every animation, controls hidden; then they play on.
    page.evaluate("() => window.dispatchEvent(new Event('beforeprint'))")
    printed = page.evaluate(ANIMATIONS_JS)
    if any(a["frame"] != 0 or a["pixels"] != s["pixels"] for a, s in zip(printed, start)):
        fail(case, "printing does not show frame 0 of every animation")
    page.emulate_media(media="print")
    shown = page.evaluate("() => Array.from(document.querySelectorAll('.mode-controls'))"
                          ".filter(c => getComputedStyle(c).display !== 'none').length")
    if shown:
        fail(case, f"{shown} animation controls are printed")
    page.emulate_media(media="screen")
    page.evaluate("() => window.dispatchEvent(new Event('afterprint'))")
    if any(a["playing"] != "true" for a in page.evaluate(ANIMATIONS_JS)):
        fail(case, "the animations do not resume after printing")
    print(f"     {case}: {len(moved)} mode animations advance, pause and print")


def check_page(browser, case, html_path, modes_json, workdir):
    page, url, errors, requests = open_offline(browser, html_path, {"width": 1300, "height": 900})
    page.wait_for_timeout(200)
    if errors:
        fail(case, f"console errors: {errors}")
    others = [u for u in requests if u != url]
    if others:
        fail(case, f"requests beyond the file itself: {others}")

    for sid in SECTIONS:
        if page.locator(f"section#{sid}").count() != 1:
            fail(case, f"section #{sid} missing")
        if page.locator(f'nav#toc a[href="#{sid}"]').count() != 1:
            fail(case, f"table of contents has no link to #{sid}")

    figures = page.evaluate(
        """(guide) => Array.from(document.querySelectorAll('figure.plot')).map(f => {
            const svg = f.querySelector('svg');
            if (!svg) return {name: f.dataset.figure, svg: false};
            const box = svg.getBoundingClientRect();
            const curves = Array.from(svg.querySelectorAll('polyline')).filter(p => {
                const n = p.getAttribute('points').trim().split(/\\s+/).length;
                const stroke = (p.getAttribute('stroke') || '').toUpperCase();
                return n >= 3 && stroke !== guide;
            }).length;
            // A × is two palette-coloured line segments of width 2.
            const crossLines = Array.from(svg.querySelectorAll('line')).filter(l =>
                l.getAttribute('stroke-width') === '2' &&
                !['#000000', '#EBEBEB', '#BEBEBE'].includes((l.getAttribute('stroke') || '').toUpperCase())
            ).length;
            return {name: f.dataset.figure, svg: true, w: box.width, h: box.height,
                    declared: Number(f.dataset.curves), curves: curves,
                    declaredCrosses: Number(f.dataset.crosses), crosses: crossLines / 2,
                    texts: svg.querySelectorAll('text').length};
        })""",
        GUIDE_GREY,
    )
    if not figures:
        fail(case, "no figure")
    for f in figures:
        if not f["svg"]:
            fail(case, f"figure {f['name']} has no svg")
            continue
        if f["w"] < 100 or f["h"] < 100:
            fail(case, f"figure {f['name']} is {f['w']}x{f['h']} px")
        if f["curves"] != f["declared"] or f["declared"] + f["declaredCrosses"] == 0:
            fail(case, f"figure {f['name']}: {f['curves']} curves drawn, {f['declared']} declared")
        if f["crosses"] != f["declaredCrosses"]:
            fail(case, f"figure {f['name']}: {f['crosses']} × drawn, {f['declaredCrosses']} declared")
        if f["texts"] < 5:
            fail(case, f"figure {f['name']}: only {f['texts']} text elements")
    names = [f["name"] for f in figures]
    expected = ["s-plane", "gust", "dutch-roll", "response-elevator", "response-aileron",
                "response-rudder"]
    for n in expected:
        if n not in names:
            fail(case, f"figure {n} missing")
    if sum(1 for n in names if n.startswith("bode-")) < 5:
        fail(case, f"fewer than 5 Bode figures: {names}")

    data = page.evaluate("JSON.parse(document.getElementById('dynstab-data').textContent)")
    if not data.get("aircraft", {}).get("name"):
        fail(case, "embedded JSON has no aircraft name")
    # Unit keys (docs/conventions.md, "JSON keys"): the condition's speed is the level trim's
    # and the modes' trim and reference speed.
    try:
        speed = data["aircraft"]["condition"]["speed_m_s"]
        for where, v in [("trim", data["trim"]["speed_m_s"]),
                         ("modes.trim", data["modes"]["trim"]["speed_m_s"]),
                         ("modes.reference", data["modes"]["reference"]["speed_m_s"]),
                         ("gust.summary.trim", data["gust"]["summary"]["trim"]["speed_m_s"])]:
            if abs(v - speed) > 1e-9 * speed:
                fail(case, f"embedded {where} speed_m_s {v} is not the condition's {speed}")
    except (KeyError, TypeError) as e:
        fail(case, f"embedded JSON lacks a unit key: {e!r}")

    if modes_json is not None:
        fq = modes_json.get("flying_qualities") or {"modes": []}
        expected_levels = {m["mode"]: m["level"] for m in fq["modes"]}
        shown = page.evaluate(
            """() => Object.fromEntries(Array.from(
                document.querySelectorAll('table.flying-qualities tr[data-mode]'))
                .map(r => [r.dataset.mode, Number(r.dataset.level)]))"""
        )
        if shown != expected_levels:
            fail(case, f"levels {shown} differ from modes --json {expected_levels}")
        efq = data["modes"].get("flying_qualities") or {"modes": []}
        embedded = {m["mode"]: m["level"] for m in efq["modes"]}
        if embedded != expected_levels:
            fail(case, f"embedded levels {embedded} differ from modes --json {expected_levels}")
        alpha = (data["modes"]["trim"].get("alpha_rad"), modes_json["trim"].get("alpha_rad"))
        if None in alpha or abs(alpha[0] - alpha[1]) > 1e-12:
            fail(case, f"embedded trim alpha_rad {alpha[0]} differs from modes --json {alpha[1]}")
    if case == "record set":
        if page.locator("figure[data-figure=record-1-loops]").count() != 1:
            fail(case, "no hysteresis-loop figure")
        if page.locator("figure[data-figure=record-1-cycles]").count() != 1:
            fail(case, "no per-cycle convergence figure")
        if not data["records"] or "Cm" not in data["records"][0]["fit"]["coefficients"]:
            fail(case, "embedded record fit missing")
        else:
            cycles = data["records"][0]["fit"]["coefficients"]["Cm"]["per_cycle"]
            if not all(c.get("t_end_s", 0) > c.get("t_start_s", 0) for c in cycles):
                fail(case, "embedded per-cycle t_start_s/t_end_s missing or out of order")

    seen = len(errors)
    check_mode_animations(page, case)
    if len(errors) > seen:
        fail(case, f"console errors while the animations played: {errors[seen:]}")

    shot = workdir / f"{re.sub('[^a-z0-9]+', '-', case)}.png"
    page.screenshot(path=str(shot), full_page=True)
    blank, ink, colours = screenshot_is_blank(shot)
    if blank:
        fail(case, f"screenshot looks blank ({ink:.3%} ink, {colours} colours)")
    page.close()
    print(f"ok   {case}: {len(figures)} figures, {sum(f['curves'] for f in figures)} curves, "
          f"screenshot {ink:.1%} ink")


def main():
    binary = Path(sys.argv[1]).resolve()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        workdir = Path(tmp)
        browser = launch(p)
        for case, args, modes_args in CASES:
            out = workdir / f"{re.sub('[^a-z0-9]+', '-', case)}.html"
            run = subprocess.run([str(binary), "report", *args, "-o", str(out)],
                                 capture_output=True, text=True)
            if run.returncode != 0:
                fail(case, f"dynstab report failed: {run.stderr}")
                continue
            # Without a terminal no progress bar: stderr holds at most the diagnostics (notes on
            # how a geometry's aircraft was built, the page's validity warnings; issue 22).
            stray = [l for l in run.stderr.splitlines()
                     if l.strip() and not l.startswith(("note: ", "warning: "))]
            if stray:
                fail(case, f"report wrote to stderr without a terminal: {stray!r}")
            refs = external_references(out.read_text())
            if refs:
                fail(case, f"external references in the file: {refs[:5]}")
            modes_json = None
            if modes_args is not None:
                m = subprocess.run([str(binary), "modes", *modes_args, "--json"],
                                   capture_output=True, text=True, check=True)
                modes_json = json.loads(m.stdout)
            check_page(browser, case, out, modes_json, workdir)
        browser.close()
    if FAILURES:
        print(f"{len(FAILURES)} failure(s)")
        sys.exit(1)
    print("report: every case passed in Chromium")


if __name__ == "__main__":
    main()
