#!/usr/bin/python3
"""The operator's page shows blasting coverage and restricted surfaces (issue 20), in headless Chromium as a
person sees it: the pixels of the 3D view's canvas and the panel's text.

1. coverage-raster --quick --realtime: the blast face's unblasted voxels are drawn red; between the first
   picture the page draws and a later one (30 voxels more blasted), the "blasted" green pixels grow and the
   coverage text's percentage rises. Negative control: two screenshots of the frozen view ("freeze the view")
   have the same green pixel count although the run goes on.
2. restricted-panel --quick --realtime: the panel's restricted points are drawn in their blue, the interlock
   line names the restricted surface's distance and counts the interlock's trips.
Keeps the screenshots in WORKDIR; stops vf2d and the browser by itself.

  check_coverage_page.py VF2D WORKDIR
"""
import io
import os
import re
import signal
import subprocess
import sys
import time

from PIL import Image
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from viewer_checks import check, failed, free_port  # noqa: E402 (beside this script)

VF2D, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)

# channels.cpp coverage_colour / kRestrictedColour (unlit points: drawn exactly, but antialiased edges).
GREEN, RED, BLUE = (40, 190, 60), (220, 40, 40), (30, 90, 255)


def pixels_of(png, rgb, tol=10):
    img = Image.open(io.BytesIO(png)).convert("RGB")
    return sum(1 for px in img.getdata() if all(abs(px[k] - rgb[k]) <= tol for k in range(3)))


def save(name, png):
    path = os.path.join(WORK, name)
    with open(path, "wb") as f:
        f.write(png)
    return path


def browser():
    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1280,800"):
        opts.add_argument(a)
    opts.binary_location = "/usr/bin/chromium"
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    d.set_page_load_timeout(30)
    return d


def start(scenario):
    port = free_port()
    p = subprocess.Popen([VF2D, "--board", "sim", "--scenario", scenario, "--quick", "--realtime", "--view-wait", "--no-status",
                          "--view-port", str(port), "--out", os.path.join(WORK, scenario)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    url = p.stdout.readline().split("operator view at ")[-1].split()[0]
    check(url == f"http://127.0.0.1:{port}/", f"{scenario}: vf2d prints the page URL {url}")
    return p, url


def stop(p):
    p.send_signal(signal.SIGTERM)
    p.communicate(timeout=60)


def canvas(d):
    return d.find_element(By.CSS_SELECTOR, "#view canvas").screenshot_as_png


def percent(d):
    m = re.search(r"coverage ([0-9.]+) %", d.find_element(By.ID, "coverage-text").text)
    return float(m.group(1)) if m else None


def coverage_run(d):
    p, url = start("coverage-raster")
    try:
        d.get(url)
        wait = WebDriverWait(d, 60, poll_frequency=0.05)
        wait.until(lambda d: d.execute_script("return window.vf2.coverage") is not None)
        # A: the first picture the page drew (the raster starts blasting as soon as the page connects).
        time.sleep(0.3)  # a frame drawn with it
        d.find_element(By.ID, "pause").click()  # freeze while the screenshot is taken
        time.sleep(0.3)
        first = d.execute_script("return window.vf2.coverage")
        text_a, pct_a = d.find_element(By.ID, "coverage-text").text, percent(d)
        a = canvas(d)
        d.find_element(By.ID, "pause").click()
        g0, r0 = pixels_of(a, GREEN), pixels_of(a, RED)
        pa = save("coverage-1.png", a)
        check(first["untouched"] > 3000, f"the first coverage picture: {first}")
        check(r0 > 1000, f"the blast face's unblasted voxels are drawn red: {r0} red pixels ({pa})")
        check(pct_a is not None, f"the coverage text: '{text_a}'")
        # B: once the raster has blasted 30 more voxels (the server re-sends the picture at most every 0.5 s).
        wait = WebDriverWait(d, 120, poll_frequency=0.1)
        wait.until(lambda d: (d.execute_script("return window.vf2.coverage") or {}).get("blasted", 0) >= first["blasted"] + 30)
        time.sleep(0.3)
        d.find_element(By.ID, "pause").click()  # freeze: the negative control below
        time.sleep(0.3)
        b = canvas(d)
        counts = d.execute_script("return window.vf2.coverage")
        text_b, pct_b = d.find_element(By.ID, "coverage-text").text, percent(d)
        g1, r1 = pixels_of(b, GREEN), pixels_of(b, RED)
        pb = save("coverage-2.png", b)
        check(g1 > g0 + 100, f"while the raster blasts, more voxels are drawn blasted green: {g0} -> {g1} green pixels ({pb})")
        check(pct_b is not None and pct_a is not None and pct_b > pct_a, f"the coverage text rises: '{text_a}' -> '{text_b}'")
        check(counts["blasted"] >= first["blasted"] + 30, f"the page's picture: {first} -> {counts}")
        time.sleep(1.5)  # the run goes on; the frozen view must not
        frozen = canvas(d)
        gf = pixels_of(frozen, GREEN)
        check(gf == g1, f"negative control: the frozen view keeps its green pixel count ({g1} -> {gf}) while the run goes on")
        d.find_element(By.ID, "pause").click()
        save("coverage-page.png", d.get_screenshot_as_png())
    finally:
        stop(p)


def restricted_run(d):
    p, url = start("restricted-panel")
    try:
        d.get(url)
        wait = WebDriverWait(d, 60, poll_frequency=0.05)
        wait.until(lambda d: (d.execute_script("return window.vf2.coverage") or {}).get("restricted", 0) > 0)
        n = d.execute_script("return window.vf2.coverage")
        check(n["restricted"] > 0 and n["untouched"] == 0, f"restricted-panel: the restricted points in the picture: {n}")
        time.sleep(0.5)
        png = canvas(d)
        blue = pixels_of(png, BLUE)
        path = save("restricted.png", png)
        check(blue > 30, f"the restricted panel is drawn in its blue: {blue} pixels ({path})")
        text = d.find_element(By.ID, "coverage-text").text
        check("not measured" in text, f"without a blast surface the coverage says so: '{text}'")
        interlock = d.find_element(By.ID, "interlock")
        wait = WebDriverWait(d, 90, poll_frequency=0.05)
        seen_holding = []

        def tripped(d):
            # Text and colour in one read: the page sets both in the same state update.
            t, cls = d.execute_script("const e = document.getElementById('interlock'); return [e.textContent, e.className]")
            if "HOLDING" in t:
                seen_holding.append((t, cls))
            m = re.search(r"\((\d+) trip", t)
            return m is not None and int(m.group(1)) > 0 and "mm" in t

        wait.until(tripped)
        check(True, f"the interlock line counts a trip and names the distance: '{interlock.text}'")
        if seen_holding:  # a trip can be shorter than the page's poll: shown when caught
            check(seen_holding[0][1] == "bad", f"while holding, the interlock line is red: '{seen_holding[0][0]}' ({seen_holding[0][1]})")
        else:
            print(f"info: the interlock's holding was not caught by the 50 ms poll (its trips: '{interlock.text}')")
        save("restricted-page.png", d.get_screenshot_as_png())
    finally:
        stop(p)


def main():
    d = browser()
    try:
        coverage_run(d)
        restricted_run(d)
    finally:
        d.quit()
    print(f"screenshots in {WORK}")
    print(f"{len(failed)} check(s) failed" if failed else "all checks hold")
    return 1 if failed else 0


sys.exit(main())
