#!/usr/bin/env python3
"""The 3-D view of a lattice (`dynstab geometry FILE --html OUT.html`) in a real browser.

Usage: check_geometry_browser.py path/to/dynstab [--page FILE.html] [--artefacts DIR]

Without --page it writes the view of examples/uav.avl with the binary (`dynstab geometry
--html`) and the stability report of that geometry with examples/uav.mass (its geometry
section holds the same view), and checks both; with
--page it checks an existing page (any page holding `.view3d` containers: the geometry page, a
report). In headless Chromium, for every view on the page:

- no console error, no page error, no request other than the file itself; the file text holds no
  external reference (src/href, url(), @import, <link>, a script with src);
- the canvas is not blank (share of non-white pixels and number of colours of a screenshot);
- a scripted drag changes the camera (data-yaw / data-pitch) and the picture (mean absolute
  pixel difference of the screenshots above a threshold); a wheel turn changes the zoom and the
  picture;
- in the top view, a click at the projected centre of the panel of the first surface with the
  largest projected area (its corners projected by the page's own
  `window.dynstabView3d.project`) picks that panel: `data-picked` is its index and the info box
  names its surface and strip;
- the front view button sets yaw and pitch to 0; unticking "panels" changes the picture;
- for print, the toolbar is hidden and the canvas is still shown.

Screenshots go to --artefacts (default target/ci-artefacts/), their paths printed. Chromium:
Debian's `chromium` (/usr/bin/chromium, or $CHROMIUM); playwright from PyPI drives it
(`playwright install` is not needed). Exits non-zero on any failure.
"""

import argparse
import io
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from offline_page import external_references, launch, open_offline  # noqa: E402

# Mean absolute difference (0–255 scale, all channels) a change of view must exceed; a
# re-render of the same view gives 0.
MIN_CHANGE = 1.0
FAILURES = []


def fail(case, message):
    FAILURES.append(f"{case}: {message}")
    print(f"FAIL {case}: {message}")


def image(png_bytes):
    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png_bytes)).convert("RGB"), dtype=float)


def blankness(pixels):
    """(share of non-white pixels, number of distinct colours)."""
    import numpy as np

    non_white = float((pixels.min(axis=2) < 235).mean())
    colours = len(np.unique(pixels.reshape(-1, 3).astype(int), axis=0))
    return non_white, colours


def difference(a, b):
    return float(abs(a - b).mean()) if a.shape == b.shape else float("inf")


class Shots:
    """Screenshots of one view's canvas, saved under the artefacts directory."""

    def __init__(self, page, view_id, directory):
        self.page, self.view_id, self.directory = page, view_id, directory

    def take(self, name):
        path = self.directory / f"view3d-{self.view_id}-{name}.png"
        data = self.page.locator(f"#{self.view_id} canvas").screenshot()
        path.write_bytes(data)
        print(f"     screenshot {path}")
        return image(data)


def attrs(page, view_id):
    return page.evaluate(
        "(id) => Object.assign({}, document.getElementById(id).dataset)", view_id)


def wait_render(page, view_id, before):
    """Waits until the view has rendered again after `before` renders (or 2 s)."""
    page.wait_for_function(
        "([id, n]) => Number(document.getElementById(id).dataset.renders) > n",
        arg=[view_id, int(before)], timeout=2000)


def canvas_centre(page, view_id):
    box = page.locator(f"#{view_id} canvas").bounding_box()
    return box["x"] + box["width"] / 2, box["y"] + box["height"] / 2


def check_drag_and_zoom(page, view_id, shots, initial):
    case = f"view {view_id}"
    a0 = attrs(page, view_id)
    x, y = canvas_centre(page, view_id)
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(x + 12 * k, y + 4 * k)
    page.mouse.up()
    wait_render(page, view_id, a0["renders"])
    a1 = attrs(page, view_id)
    if a1["yaw"] == a0["yaw"] or a1["pitch"] == a0["pitch"]:
        fail(case, f"a drag left the camera at yaw {a1['yaw']}, pitch {a1['pitch']}")
    dragged = shots.take("dragged")
    change = difference(initial, dragged)
    if change < MIN_CHANGE:
        fail(case, f"a drag changed the picture by only {change:.2f} (mean |Δ|)")
    page.mouse.move(x + 40, y - 30)
    page.mouse.wheel(0, -400)
    wait_render(page, view_id, a1["renders"])
    a2 = attrs(page, view_id)
    if float(a2["zoom"]) <= float(a1["zoom"]):
        fail(case, f"a wheel turn up did not zoom in: {a1['zoom']} → {a2['zoom']}")
    zoomed = shots.take("zoomed")
    zoom_change = difference(dragged, zoomed)
    if zoom_change < MIN_CHANGE:
        fail(case, f"a zoom changed the picture by only {zoom_change:.2f}")
    return change, zoom_change


def largest_panel(page, view_id):
    """Index, centre (viewport px) and surface of the first surface's panel with the largest
    projected area, from the data block and the page's projection."""
    return page.evaluate(
        """(id) => {
            const api = window.dynstabView3d, v = api.views[id], d = v.d;
            let best = -1, bestArea = 0, centre = null;
            for (let i = 0; i < d.nPanels; i++) {
                if (d.stripSurface[d.panelStrip[i]] !== 0) continue;
                const q = [0, 1, 2, 3].map(k => {
                    const p = d.corners[4 * i + k];
                    return api.project(id, [d.points[3 * p], d.points[3 * p + 1], d.points[3 * p + 2]]);
                });
                let area = 0;
                for (let k = 0; k < 4; k++) {
                    const a = q[k], b = q[(k + 1) % 4];
                    area += a[0] * b[1] - b[0] * a[1];
                }
                area = Math.abs(area) / 2;
                if (area > bestArea) { bestArea = area; best = i; }
            }
            const c = api.project(id, api.panelCentre(id, best));
            return {index: best, x: c[0], y: c[1], area: bestArea,
                    surface: d.surfaces[0], strip: d.panelStrip[best]};
        }""",
        view_id,
    )


def check_pick(page, view_id, shots):
    case = f"view {view_id}"
    before = attrs(page, view_id)["renders"]
    page.locator(f'#{view_id} button[data-view="top"]').click()
    wait_render(page, view_id, before)
    target = largest_panel(page, view_id)
    if target["index"] < 0 or target["area"] < 4:
        fail(case, f"no panel of the first surface large enough to click: {target}")
        return target
    page.mouse.click(target["x"], target["y"])
    page.wait_for_timeout(100)
    a = attrs(page, view_id)
    info = page.locator(f"#{view_id} .view3d-pick").inner_text()
    if a.get("picked") != str(target["index"]):
        fail(case, f"click on panel {target['index']} picked {a.get('picked')!r} ({info})")
    expected = f"surface {target['surface']}, strip {target['strip'] + 1},"
    if expected not in info:
        fail(case, f"info box {info!r} does not say {expected!r}")
    shots.take("picked")
    return target


def check_views_and_toggles(page, view_id, shots):
    case = f"view {view_id}"
    before = attrs(page, view_id)["renders"]
    page.locator(f'#{view_id} button[data-view="front"]').click()
    wait_render(page, view_id, before)
    a = attrs(page, view_id)
    if float(a["yaw"]) != 0.0 or float(a["pitch"]) != 0.0:
        fail(case, f"front view at yaw {a['yaw']}, pitch {a['pitch']}")
    before = attrs(page, view_id)["renders"]
    page.locator(f'#{view_id} button[data-view="iso"]').click()
    wait_render(page, view_id, before)
    with_panels = shots.take("iso")
    before = attrs(page, view_id)["renders"]
    page.locator(f'#{view_id} input[data-show="panels"]').uncheck()
    wait_render(page, view_id, before)
    without = shots.take("no-panels")
    change = difference(with_panels, without)
    if change < MIN_CHANGE:
        fail(case, f"unticking panels changed the picture by only {change:.2f}")
    page.locator(f'#{view_id} input[data-show="panels"]').check()
    return change


def check_print(page, view_id):
    case = f"view {view_id}"
    page.emulate_media(media="print")
    shown = page.evaluate(
        """(id) => {
            const root = document.getElementById(id);
            const bar = getComputedStyle(root.querySelector('.view3d-toolbar')).display;
            const box = root.querySelector('canvas').getBoundingClientRect();
            return {bar: bar, w: box.width, h: box.height};
        }""",
        view_id,
    )
    page.emulate_media(media="screen")
    if shown["bar"] != "none":
        fail(case, f"the toolbar prints (display {shown['bar']})")
    if shown["w"] < 100 or shown["h"] < 100:
        fail(case, f"the canvas prints at {shown['w']}×{shown['h']} px")


def check_page(browser, html_path, artefacts):
    case = html_path.name
    refs = external_references(html_path.read_text())
    if refs:
        fail(case, f"external references in the file: {refs[:5]}")
    page, url, errors, requests = open_offline(browser, html_path, {"width": 1200, "height": 860})
    ids = page.evaluate("Array.from(document.querySelectorAll('.view3d')).map(e => e.id)")
    if not ids:
        fail(case, "no .view3d container on the page")
    for view_id in ids:
        try:
            page.wait_for_selector(f'#{view_id}[data-ready="1"][data-renders]', timeout=5000)
        except Exception:  # noqa: BLE001 - reported as a failure with the page's own error
            fail(case, f"view {view_id} never rendered: {attrs(page, view_id).get('error')}")
            continue
        failures_before = len(FAILURES)
        page.locator(f"#{view_id}").scroll_into_view_if_needed()
        shots = Shots(page, view_id, artefacts)
        initial = shots.take("initial")
        ink, colours = blankness(initial)
        if ink < 0.01 or colours < 20:
            fail(case, f"view {view_id} looks blank ({ink:.2%} ink, {colours} colours)")
        drag, zoom = check_drag_and_zoom(page, view_id, shots, initial)
        target = check_pick(page, view_id, shots)
        toggle = check_views_and_toggles(page, view_id, shots)
        check_print(page, view_id)
        if len(FAILURES) > failures_before:
            continue
        print(f"ok   {case} view {view_id}: {ink:.1%} ink, {colours} colours; drag Δ {drag:.1f}, "
              f"zoom Δ {zoom:.1f}, panels-off Δ {toggle:.1f}; picked panel {target['index']} "
              f"of {target['surface']}")
    if errors:
        fail(case, f"console or page errors: {errors}")
    others = [u for u in requests if u != url]
    if others:
        fail(case, f"requests beyond the file itself: {others}")
    page.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary", nargs="?", help="path to the dynstab binary")
    parser.add_argument("--page", type=Path, help="check this existing page instead")
    parser.add_argument("--artefacts", type=Path, default=ROOT / "target/ci-artefacts",
                        help="directory for the screenshots")
    args = parser.parse_args()
    if args.binary is None and args.page is None:
        parser.error("give the dynstab binary or --page FILE.html")
    start = time.monotonic()
    args.artefacts.mkdir(parents=True, exist_ok=True)
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        pages = []
        if args.page is not None:
            pages.append(args.page)
        else:
            # The geometry page, and the stability report of the same geometry, whose geometry
            # section embeds the same view beside the mode animations' canvases.
            binary = str(Path(args.binary).resolve())
            geometry = ROOT / "examples/uav.avl"
            commands = [
                ("uav-view3d.html", [binary, "geometry", str(geometry), "--html"]),
                ("uav-report.html", [binary, "report", str(geometry), "--mass",
                                     str(ROOT / "examples/uav.mass"), "--speed", "20", "-o"]),
            ]
            for name, command in commands:
                html = Path(tmp) / name
                run = subprocess.run(command + [str(html)], capture_output=True, text=True)
                if run.returncode != 0 or not html.exists():
                    fail(name, f"{' '.join(command[1:3])} failed (exit {run.returncode}): "
                               f"{run.stderr}")
                else:
                    pages.append(html)
        for html in pages:
            if html.exists():
                # playwright gives the browser a fresh temporary profile of its own.
                browser = launch(p)
                check_page(browser, html, args.artefacts)
                browser.close()
            else:
                fail(str(html), "no such file")
    print(f"({time.monotonic() - start:.1f} s)")
    if FAILURES:
        print(f"{len(FAILURES)} failure(s)")
        sys.exit(1)
    print("geometry 3-D view: every check passed in Chromium")


if __name__ == "__main__":
    main()
