#!/usr/bin/python3
"""The explorer in a browser: `booming explore --serve 0` on a headless machine, Debian's headless Chromium
driven by ChromeDriver (the W3C WebDriver protocol, spoken here with urllib alone). The page loads and shows
frames; a drag over the bed orbits the camera; a drag on the theta slider (inside the frame's pixels: the
ImGui slider itself) re-tilts the chute; the space key pauses; the frames before and after differ.

Usage: explore_browser_test.py BOOMING"""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

import numpy as np

booming = sys.argv[1]
work = tempfile.mkdtemp()
procs = []
failures = []


def fail(what):
    print("FAILED:", what)
    failures.append(what)


def http(method, url, body=None, timeout=60):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=timeout) as r:
        raw = r.read()
        return json.loads(raw) if raw[:1] in (b"{", b"[") else raw


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait(condition, seconds=30.0, what=""):
    end = time.time() + seconds
    while time.time() < end:
        try:
            if condition():
                return True
        except Exception:
            pass
        time.sleep(0.1)
    return False


def frame_pixels(base):
    raw = http("GET", base + "/frame.jpg?after=0")
    jpeg = os.path.join(work, "frame.jpg")
    with open(jpeg, "wb") as f:
        f.write(raw)
    rgb = subprocess.run(["ffmpeg", "-loglevel", "error", "-i", jpeg, "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(rgb, np.uint8).astype(int)


try:
    small = ["--set", "grains.count=600", "--set", "box.lx=10", "--set", "box.ly=5", "--set", "pour.time=5",
             "--set", "tilt.time=2", "--set", "pour.kn=2e5", "--set", "ramp.time=0"]
    explorer = subprocess.Popen([booming, "--threads", "1", "explore", "teaching-demo", *small, "--serve", "0",
                                 "--headless", "-o", os.path.join(work, "out"), "--quit-after", "150"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    procs.append(explorer)
    line = explorer.stdout.readline()
    match = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
    if not match:
        raise SystemExit("FAILED: the explorer did not say where it serves: " + line)
    base = f"http://127.0.0.1:{match.group(1)}"
    state = lambda: http("GET", base + "/state")
    if not wait(lambda: state().get("frames", 0) > 5, 120):
        raise SystemExit("FAILED: the explorer drew no frames")

    port = free_port()
    driver = subprocess.Popen(["chromedriver", f"--port={port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs.append(driver)
    wd = f"http://127.0.0.1:{port}"
    wait(lambda: http("GET", wd + "/status")["value"]["ready"], 30)
    caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
        "binary": "/usr/bin/chromium",
        "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1100,700"]}}}}
    session = http("POST", wd + "/session", caps)["value"]["sessionId"]
    s = f"{wd}/session/{session}"
    try:
        http("POST", s + "/url", {"url": base + "/"})
        js = lambda code: http("POST", s + "/execute/sync", {"script": code, "args": []})["value"]
        if not wait(lambda: int(js("return document.getElementById('frames').textContent")) >= 3, 60):
            fail("the page shows no frames")
        element = http("POST", s + "/element", {"using": "css selector", "value": "#view"})["value"]
        element = next(iter(element.values()))
        w, h = state()["size"]

        def pointer(actions):  # pixel coordinates of the frame; W3C element origins are its centre
            seq = []
            for a in actions:
                if a[0] == "move":
                    seq.append({"type": "pointerMove", "duration": 50, "x": int(a[1] - w / 2), "y": int(a[2] - h / 2),
                                "origin": {"element-6066-11e4-a52e-4f735466cecf": element}})
                elif a[0] == "pause":
                    seq.append({"type": "pause", "duration": a[1]})
                else:
                    seq.append({"type": "pointer" + a[0].capitalize(), "button": 0})
            http("POST", s + "/actions", {"actions": [{"type": "pointer", "id": "mouse",
                                                        "parameters": {"pointerType": "mouse"}, "actions": seq}]})

        before = frame_pixels(base)
        orbit0 = state()["camera"]["orbit"]
        x0 = int(0.5 * w)
        pointer([("move", x0, int(0.6 * h)), ("down",), *[("move", x0 + 20 * k, int(0.6 * h)) for k in range(1, 6)],
                 ("pause", 200), ("up",)])
        if not wait(lambda: abs(state()["camera"]["orbit"] - orbit0 - 40) < 1.0, 20):
            fail(f"a 100 px drag in the page did not orbit by 40 degrees: {state()['camera']}")

        rect = state()["widgets"]["theta"]["rect"]
        pad = 7
        tx = rect[0] + pad + (30 / 45) * (rect[2] - rect[0] - 2 * pad)
        ty = (rect[1] + rect[3]) / 2
        pointer([("move", tx, ty), ("down",), ("pause", 300), ("up",)])
        if not wait(lambda: abs(state()["theta"] - 30) < 0.8 and abs(state()["theta_applied"] - state()["theta"]) < 1e-6, 20):
            fail(f"the theta slider in the page: theta {state()['theta']}, applied {state()['theta_applied']}")

        http("POST", s + "/actions", {"actions": [{"type": "key", "id": "keyboard", "actions": [
            {"type": "keyDown", "value": " "}, {"type": "pause", "duration": 100}, {"type": "keyUp", "value": " "}]}]})
        if not wait(lambda: state()["playing"] is False and state()["last_key"] == "space", 20):
            fail("the space key in the page did not pause")

        time.sleep(0.5)
        after = frame_pixels(base)
        changed = float((np.abs(before - after) > 30).mean())
        received = js("return document.getElementById('frames').textContent")
        print(f"frame pixels changed: {changed:.2f}; frames received by the page: {received}")
        if changed < 0.1:
            fail("the frames before and after the changes hardly differ")
    finally:
        http("DELETE", s)
finally:
    for p in procs:
        p.terminate()
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
    shutil.rmtree(work, ignore_errors=True)

if failures:
    sys.exit(1)
print("explore in a browser: frames, orbit, slider and keys all work")
