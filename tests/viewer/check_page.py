#!/usr/bin/python3
"""The operator's page in a real browser (headless Chromium via chromedriver, python3-selenium): what a
person would see. Starts the sim board (ibeam-blast --quick --realtime --view-wait), opens the page and
asserts: the banner text changes and turns red when the scenario presses the e-stop; one clearance bar per
capsule (the count from the server's own vf2.State, read by python3-websockets); the robot moves between two
screenshots — with the negative control that two screenshots of a frozen view are identical. Keeps the
screenshots in WORKDIR; stops vf2d and the browser by itself.

  check_page.py VF2D WORKDIR
"""
import asyncio
import io
import json
import os
import signal
import socket
import subprocess
import sys
import time

import websockets
from PIL import Image, ImageChops
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from viewer_checks import check, failed, free_port  # noqa: E402 (beside this script)

VF2D, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)


async def capsule_count(port):
    async with websockets.connect(f"ws://127.0.0.1:{port}/", subprotocols=["foxglove.websocket.v1"], max_size=2**26) as ws:
        await ws.recv()
        adv = json.loads(await ws.recv())
        state = next(c for c in adv["channels"] if c["topic"] == "/vf2/state")
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": state["id"]}]}))
        while True:
            m = await asyncio.wait_for(ws.recv(), 30)
            if isinstance(m, bytes):
                return len(json.loads(m[13:])["clearance_m"])


def canvas_png(driver):
    return driver.find_element(By.CSS_SELECTOR, "#view canvas").screenshot_as_png


def differing_pixels(a, b):
    diff = ImageChops.difference(Image.open(io.BytesIO(a)).convert("RGB"), Image.open(io.BytesIO(b)).convert("RGB"))
    return sum(1 for px in diff.getdata() if max(px) > 24)


def save(name, png):
    path = os.path.join(WORK, name)
    with open(path, "wb") as f:
        f.write(png)
    return path


def main():
    port = free_port()
    vf2d = subprocess.Popen([VF2D, "--board", "sim", "--scenario", "ibeam-blast", "--quick", "--realtime", "--view-wait", "--no-status",
                             "--view-port", str(port), "--out", os.path.join(WORK, "run")],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    url = vf2d.stdout.readline().split("operator view at ")[-1].split()[0]
    check(url == f"http://127.0.0.1:{port}/", f"vf2d prints the page URL {url}")
    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1280,800"):
        opts.add_argument(a)
    opts.binary_location = "/usr/bin/chromium"
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    driver.set_page_load_timeout(30)
    try:
        driver.get(url)  # the page connects: --view-wait lets the run start
        wait = WebDriverWait(driver, 40, poll_frequency=0.05)
        banner = driver.find_element(By.ID, "banner")
        # Power-up latches a stop (red too); the state right before the scenario's press is Teleop.
        wait.until(lambda d: banner.text.startswith("Teleop"))
        first = banner.text
        first_class = banner.get_attribute("class")
        check("E-STOP" not in first and "estop" not in first_class, f"banner before the e-stop: '{first}' ({first_class})")
        n = asyncio.run(capsule_count(port))
        wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#clearances .row.clearance")) == n)
        rows = driver.find_elements(By.CSS_SELECTOR, "#clearances .row.clearance")
        check(len(rows) == n and n > 0, f"one clearance bar per capsule: {len(rows)} bars, {n} capsules")
        wait.until(lambda d: "E-STOP" in banner.text)
        estop_text, estop_class = banner.text, banner.get_attribute("class")
        colour = driver.execute_script("return getComputedStyle(document.getElementById('banner')).backgroundColor")
        save("page-estop.png", driver.get_screenshot_as_png())
        check(estop_text != first and "E-STOP" in estop_text and "e-stop" in estop_text, f"banner on the e-stop: '{estop_text}'")
        check("estop" in estop_class and colour == "rgb(179, 21, 28)", f"banner red on the e-stop: {colour}")
        # After the re-arm the arm follows the planned raster: it moves.
        wait.until(lambda d: "PathFollow" in banner.text)
        time.sleep(1.0)
        pause = driver.find_element(By.ID, "pause")
        pause.click()  # freeze the view: the negative control
        time.sleep(0.3)
        a = canvas_png(driver)
        nozzle_a = driver.execute_script("return window.vf2.nozzle")
        time.sleep(1.0)
        a2 = canvas_png(driver)
        frozen = differing_pixels(a, a2)
        check(frozen == 0, f"negative control: two screenshots of the frozen view differ in {frozen} pixels")
        pause.click()
        time.sleep(2.5)
        pause.click()
        time.sleep(0.3)
        b = canvas_png(driver)
        nozzle_b = driver.execute_script("return window.vf2.nozzle")
        moved = differing_pixels(a, b)
        pa, pb = save("page-view-1.png", a), save("page-view-2.png", b)
        check(moved > 200, f"the robot moves between two screenshots 2.5 s apart: {moved} pixels differ ({pa}, {pb})")
        dist = sum((nozzle_a[k] - nozzle_b[k]) ** 2 for k in "xyz") ** 0.5 if nozzle_a and nozzle_b else 0.0
        check(dist > 0.01, f"the nozzle the page draws moved {dist * 1000:.0f} mm")
        pause.click()
        save("page-pathfollow.png", driver.get_screenshot_as_png())
        logs = driver.find_element(By.ID, "log").text
        check("e-stop pressed" in logs, "the log panel shows the e-stop")
        timing = driver.find_element(By.ID, "timing").text
        check(timing.startswith("tick p50"), f"timing panel: {timing}")
    finally:
        driver.quit()
        vf2d.send_signal(signal.SIGTERM)
        vf2d.communicate(timeout=60)
    print(f"screenshots in {WORK}")
    print(f"{len(failed)} check(s) failed" if failed else "all checks hold")
    return 1 if failed else 0


sys.exit(main())
