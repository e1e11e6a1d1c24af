#!/usr/bin/env python3
"""Page size and time to first render of the geometry views in headless Chromium.

Usage: geometry_render.py PATH_TO_DYNSTAB [--reps 5]

Pages: `dynstab geometry b737.avl --plot b737.svg --html b737.html` (AVL's 737 example,
crates/dynstab/tests/data/avl/b737.avl: 1,505 vortices) and the stability report of the same
geometry with a rough 737-800 mass file (written here: 65 t, CG at 60 ft, Lunit = 0.3048 m;
the report needs a mass to fly the aircraft) — the report's geometry section holds the same
3-D view plus the three-view and the loading. Printed per page: the file size, the time of
the dynstab command that wrote it, and in Chromium (Debian's /usr/bin/chromium driven by
playwright from PyPI, software rendering, --disable-gpu) the time from navigation start to
the 3-D view's first drawn frame (its `data-renders` attribute turning 1, recorded by a
MutationObserver installed before the page loads) and the mean time of one redraw during a
drag (10 drag steps). Best and median of --reps loads. Machine: 2-core CI-class VM.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[2]
B737 = ROOT / "crates/dynstab/tests/data/avl/b737.avl"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update"]

# A rough 737-800 at its operating empty weight plus payload: 65,000 kg, inertias of the
# published class (Roskam's radii of gyration), the CG at the wing's quarter MAC (60 ft, the
# file's Xref). Only for timing the report: not a validated mass model.
MASS = """# rough 737-800 mass for the geometry_render benchmark (not validated)
Lunit = 0.3048 m
Munit = 1.0 kg
Tunit = 1.0 s
g   = 9.81
rho = 0.38
#  mass     x      y     z      Ixx      Iyy      Izz   (kg, ft, kg*ft^2: Munit, Lunit)
65000.0  60.0   0.0   0.0   1.3e7   3.2e7   4.4e7
"""

OBSERVER = """
window.__firstRender = null;
new MutationObserver((records, observer) => {
  for (const r of records) {
    if (r.attributeName === 'data-renders' && r.target.dataset.renders === '1'
        && window.__firstRender === null) {
      window.__firstRender = performance.now();
      observer.disconnect();
    }
  }
}).observe(document, {attributes: true, subtree: true, attributeFilter: ['data-renders']});
"""


def timed(cmd):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - start


def render_times(browser, page_path, reps):
    first, redraw = [], []
    for _ in range(reps):
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.add_init_script(OBSERVER)
        page.goto(page_path.as_uri())
        page.wait_for_function("window.__firstRender !== null", timeout=60000)
        first.append(page.evaluate("window.__firstRender") / 1000.0)
        view = page.locator(".view3d canvas").first
        view.scroll_into_view_if_needed()
        box = view.bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        before = int(page.locator(".view3d").first.get_attribute("data-renders"))
        start = time.perf_counter()
        page.mouse.move(x, y)
        page.mouse.down()
        for k in range(10):
            page.mouse.move(x + 8 * (k + 1), y + 3 * (k + 1))
        page.mouse.up()
        page.wait_for_function(
            f"Number(document.querySelector('.view3d').dataset.renders) >= {before + 10}",
            timeout=60000)
        redraw.append((time.perf_counter() - start) / 10)
        page.close()
    return first, redraw


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dynstab")
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        mass = tmp / "b737.mass"
        mass.write_text(MASS)
        geometry_page, report_page = tmp / "b737.html", tmp / "b737-report.html"
        t_geometry = timed([a.dynstab, "geometry", str(B737), "--plot", str(tmp / "b737.svg"),
                            "--html", str(geometry_page)])
        t_report = timed([a.dynstab, "report", str(B737), "--mass", str(mass), "--speed", "230",
                          "--altitude", "10000", "-o", str(report_page)])
        chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, headless=True,
                                        args=CHROMIUM_ARGS)
            for name, path, t in [("geometry --html", geometry_page, t_geometry),
                                  ("report", report_page, t_report)]:
                first, redraw = render_times(browser, path, a.reps)
                print(f"b737 {name}: {path.stat().st_size / 1e3:.0f} kB written in {t:.2f} s; "
                      f"first 3-D frame {min(first):.3f} s (median {statistics.median(first):.3f}), "
                      f"redraw during a drag {min(redraw) * 1e3:.0f} ms "
                      f"(median {statistics.median(redraw) * 1e3:.0f})")
            print(f"three-view SVG: {(tmp / 'b737.svg').stat().st_size / 1e3:.0f} kB")
            browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
