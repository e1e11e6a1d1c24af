#!/usr/bin/env python3
"""Every plot type of dynstab renders the same in two SVG renderers.

Usage: check_plots.py path/to/dynstab

Draws one plot of each kind (simulate, sweep with a diverging run, modes s-plane, bode,
dutch-roll, fit forced hysteresis loops) as SVG and PNG, then:
- element checks on the SVG text: no `opacity="1"` (ImageMagick's renderer fills every such
  `fill="none"` polyline black), rotate() written with spaces, no tick label longer than 9
  characters (short forms), sweep legends rounded (no 10+ digit numbers);
- renders the SVG with librsvg (`rsvg-convert`) and with Chromium (headless screenshot of the
  file) at the same size and compares, per palette colour, the number of pixels of that colour:
  both renderers must draw the same set of curve colours, with counts within 35 % (line
  anti-aliasing differs between renderers), and neither may be mostly dark (the black-fill
  failure); the PNG dynstab writes itself must show the same curve colours;
- with ImageMagick (`convert`) present, its rendering must not be mostly dark either;
Exits non-zero on any failure.
"""

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PALETTE = [(31, 119, 180), (214, 39, 40), (44, 160, 44), (255, 127, 14), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (23, 190, 207)]
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars",
]
FAILURES = []


def fail(msg):
    FAILURES.append(msg)
    print("FAIL", msg)


def plots(binary, out):
    forced = ROOT / "examples/data/forced-pitch.csv"
    return {
        "simulate": [binary, "simulate", "seed2-fighter", "--input", "elevator:3211:6:1",
                     "--duration", "10", "--plot", out / "simulate.svg"],
        "sweep": [binary, "sweep", "navion", "--trim", "--input", "elevator:doublet:2:1",
                  "--duration", "10", "--param", "Cm_alpha=-1.5:0.3:4", "--plot",
                  out / "sweep.svg"],
        "modes": [binary, "modes", "navion", "--plot", out / "modes.svg"],
        "bode": [binary, "bode", "navion", "--from", "elevator", "--to", "q", "--plot",
                 out / "bode.svg"],
        "dutch-roll": [binary, "dutch-roll", "navion", "--crosswind", "step:5,1", "--plot",
                       out / "dutch-roll.svg"],
        "fit": [binary, "fit", "forced", forced, "--axis", "pitch", "--cycles", "all",
                "--plot", out / "fit.svg"],
    }


def colour_counts(png):
    from PIL import Image

    img = Image.open(png).convert("RGB")
    counts = [0] * len(PALETTE)
    dark = 0
    pixels = list(img.get_flattened_data() if hasattr(img, 'get_flattened_data') else img.getdata())
    for p in pixels:
        if max(p) < 60:
            dark += 1
        for i, c in enumerate(PALETTE):
            if abs(p[0] - c[0]) + abs(p[1] - c[1]) + abs(p[2] - c[2]) < 60:
                counts[i] += 1
                break
    return counts, dark / len(pixels), img.size


def svg_size(text):
    m = re.search(r'<svg[^>]*width="(\d+)"[^>]*height="(\d+)"', text)
    return int(m.group(1)), int(m.group(2))


def element_checks(name, text):
    if 'opacity="1"' in text:
        fail(f"{name}: SVG still has opacity=\"1\"")
    if re.search(r"rotate\([^)]*,", text):
        fail(f"{name}: rotate() with commas")
    for label in re.findall(r"<text[^>]*>([^<]*)</text>", text):
        label = label.strip()
        if re.fullmatch(r"[-−0-9.e+]+", label) and len(label) > 9:
            fail(f"{name}: long tick label {label!r}")
        if re.search(r"\d{10,}", label):
            fail(f"{name}: unrounded number in {label!r}")


def compare(name, a, b, what, counts=True):
    """Same curve colours in both renderings (and, with `counts`, similar pixel counts; the
    PNG of plotters' own rasteriser draws lines without anti-aliasing, so only colours)."""
    (ca, da, _), (cb, db, _) = a, b
    for dark, who in ((da, what[0]), (db, what[1])):
        if dark > 0.2:
            fail(f"{name}: {who} rendering is {dark:.0%} dark (filled polylines?)")
    total = max(sum(ca), 1)
    for i, (x, y) in enumerate(zip(ca, cb)):
        # Colours with a visible share in one renderer must be there in the other.
        if max(x, y) > 0.01 * total:
            if min(x, y) == 0 or (counts and abs(x - y) > 0.35 * max(x, y)):
                fail(f"{name}: palette colour {i} has {x} px in {what[0]}, {y} px in {what[1]}")


def main():
    binary = str(Path(sys.argv[1]).resolve())
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        out = Path(tmp)
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", headless=True,
                                    args=CHROMIUM_ARGS)  # playwright: fresh profile
        for name, cmd in plots(binary, out).items():
            cmd = [str(c) for c in cmd]
            subprocess.run(cmd, check=True, capture_output=True)
            png_cmd = [c.replace(".svg", ".png") for c in cmd]
            subprocess.run(png_cmd, check=True, capture_output=True)
            svg = out / f"{name}.svg"
            text = svg.read_text()
            element_checks(name, text)
            w, h = svg_size(text)
            rsvg = out / f"{name}.rsvg.png"
            subprocess.run(["rsvg-convert", "-w", str(w), "-h", str(h), "-b", "white",
                            "-o", str(rsvg), str(svg)], check=True)
            page = browser.new_page(viewport={"width": w, "height": h})
            page.goto(svg.resolve().as_uri())
            chrome = out / f"{name}.chromium.png"
            page.screenshot(path=str(chrome))
            page.close()
            c_rsvg, c_chrome, c_own = (colour_counts(rsvg), colour_counts(chrome),
                                        colour_counts(out / f"{name}.png"))
            compare(name, c_rsvg, c_chrome, ("rsvg", "chromium"))
            compare(name, c_rsvg, c_own, ("rsvg", "dynstab PNG"), counts=False)
            if shutil.which("convert"):
                magick = out / f"{name}.magick.png"
                r = subprocess.run(["convert", "-density", "96", str(svg), str(magick)],
                                   capture_output=True)
                if r.returncode == 0:
                    _, dark, _ = colour_counts(magick)
                    if dark > 0.2:
                        fail(f"{name}: ImageMagick rendering is {dark:.0%} dark")
            used = sum(1 for x in c_rsvg[0] if x > 0.01 * max(sum(c_rsvg[0]), 1))
            print(f"ok   {name}: {w}x{h}, {used} curve colours agree in rsvg, Chromium, PNG")
        browser.close()
    if FAILURES:
        print(f"{len(FAILURES)} failure(s)")
        sys.exit(1)
    print("plots: every plot type renders the same in two SVG renderers")


if __name__ == "__main__":
    main()
