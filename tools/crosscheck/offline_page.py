"""Shared by the browser checks (check_report_browser.py, check_geometry_browser.py): how
Chromium is launched, what counts as an external reference in a page's text, and a page
opened with every request but the file itself refused and recorded.

Chromium: Debian's `chromium` (/usr/bin/chromium, or $CHROMIUM); playwright from PyPI drives it
(`playwright install` is not needed).
"""

import os
import re

CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]


def launch(playwright):
    """Headless Chromium, a fresh temporary profile (playwright's)."""
    chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    return playwright.chromium.launch(executable_path=chromium, headless=True,
                                      args=CHROMIUM_ARGS)


def external_references(text):
    """What in a page's text would load something: src/href not starting with '#', url(),
    @import, <link>, a script with a src, or an inline script that names a URL or fetches."""
    found = []
    for m in re.finditer(r'\b(?:src|href)\s*=\s*["\']?([^"\'\s>]*)', text):
        if not m.group(1).startswith("#"):
            found.append(m.group(0))
    found += re.findall(r"url\s*\(", text)
    found += re.findall(r"@import", text)
    found += re.findall(r"<link\b", text)
    for m in re.finditer(r"<script\b([^>]*)>(.*?)</script>", text, re.S):
        attributes, body = m.group(1), m.group(2)
        if re.search(r"\bsrc\b", attributes):
            found.append(f"<script{attributes}>")
        elif 'type="application/json"' not in attributes:
            for bad in re.findall(
                    r"https?://|\bfetch\s*\(|XMLHttpRequest|\bimport\s*\(|WebSocket|sendBeacon",
                    body):
                found.append(f"script uses {bad}")
    return found


def open_offline(browser, html_path, viewport):
    """Opens the file `html_path` in a new page of `viewport` size, refusing every other
    request. Returns (page, url, errors, requests): the console errors and page errors and the
    URLs requested are appended to the two lists as the page runs."""
    page = browser.new_page(viewport=viewport)
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    url = html_path.resolve().as_uri()
    requests = []

    def route(r):
        requests.append(r.request.url)
        if r.request.url == url:
            r.continue_()
        else:
            r.abort()

    page.route("**/*", route)
    page.goto(url, wait_until="load")
    return page, url, errors, requests
