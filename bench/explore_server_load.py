#!/usr/bin/env python3
"""The explorer's server under load, on localhost only, bounded in clients and time: `booming explore --serve 0
--headless` on a small bed, first watched by one page-like client (baseline), then by CLIENTS pollers at once
beside slow readers (a frame read at 2 KB/s), abandoned long polls (closed after 50 ms, again and again) and
input posters (good batches and malformed ones). Measured: the explorer's own frame rate (/state), each
normal poller's frames per second, the statuses answered, and the explorer's resident memory over time.

    bench/explore_server_load.py BOOMING [SECONDS] [CLIENTS]
"""
import json
import os
import re
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

booming = sys.argv[1]
seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
clients = int(sys.argv[3]) if len(sys.argv) > 3 else 24
work = tempfile.mkdtemp()
small = ["--set", "grains.count=600", "--set", "box.lx=10", "--set", "box.ly=5", "--set", "pour.time=5",
         "--set", "tilt.time=2", "--set", "pour.kn=2e5", "--set", "ramp.time=0"]
explorer = subprocess.Popen([booming, "--threads", "1", "explore", "teaching-demo", *small, "--serve", "0", "--headless",
                             "-o", os.path.join(work, "out"), "--quit-after", str(int(3 * seconds + 200))],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
port = int(re.search(r"http://127\.0\.0\.1:(\d+)/", explorer.stdout.readline()).group(1))


def request(raw, timeout=5.0, read_rate=None):
    """Sends raw bytes, returns (status, body bytes); read_rate: bytes per second to read at (a slow reader)."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    try:
        s.sendall(raw)
        data = b""
        while True:
            chunk = s.recv(256 if read_rate else 65536)
            if not chunk:
                break
            data += chunk
            if read_rate:
                time.sleep(len(chunk) / read_rate)
            head, _, body = data.partition(b"\r\n\r\n")
            m = re.search(rb"Content-Length: (\d+)", head)
            if m and len(body) >= int(m.group(1)):
                break
        status = int(data.split(b" ", 2)[1]) if data.startswith(b"HTTP/1.1 ") else 0
        return status, data
    finally:
        s.close()


def get(path, **kw):
    return request(f"GET {path} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n".encode(), **kw)


def state():
    return json.loads(get("/state")[1].partition(b"\r\n\r\n")[2])


def rss_mb():
    with open(f"/proc/{explorer.pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1)) / 1024.0


deadline = time.time() + 300
while state().get("frames", 0) < 5:
    if time.time() > deadline:
        sys.exit("FAILED: the explorer drew no frames")
    time.sleep(0.5)

statuses = {}
lock = threading.Lock()
stop = threading.Event()


def count(status):
    with lock:
        statuses[status] = statuses.get(status, 0) + 1


def poller(rates):
    seq, got, t0 = 0, 0, time.time()
    while not stop.is_set():
        try:
            status, data = get(f"/frame.jpg?after={seq}")
        except OSError:
            count("error")
            continue
        count(status)
        if status == 503:
            time.sleep(0.1)  # as the page does
        if status == 200:
            seq = int(re.search(rb"X-Frame: (\d+)", data).group(1))
            got += 1
    rates.append(got / (time.time() - t0))


def slow_reader():
    while not stop.is_set():
        try:
            count(get("/frame.jpg?after=0", timeout=10, read_rate=2000)[0])
        except OSError:
            count("dropped")  # the server's write timeout ended it: as designed


def abandoner():
    while not stop.is_set():
        try:
            s = socket.create_connection(("127.0.0.1", port), timeout=2)
            s.sendall(b"GET /frame.jpg?after=999999999 HTTP/1.1\r\nHost: localhost\r\n\r\n")
            time.sleep(0.05)
            s.close()
            count("abandoned")
        except OSError:
            count("error")


def poster():
    good = b'[{"type":"move","x":100,"y":100},{"type":"wheel","dy":0}]'
    bad = b'[{"type":"move","x":"oops"}'
    k = 0
    while not stop.is_set():
        body = good if k % 2 == 0 else bad
        k += 1
        try:
            count(request(b"POST /input HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\nContent-Length: %d\r\n\r\n%s"
                          % (len(body), body))[0])
        except OSError:
            count("error")
        time.sleep(0.02)


def phase(n_pollers, n_slow, n_abandon, n_post, length):
    rates, threads, memory, fps = [], [], [], []
    stop.clear()
    for f, n in ((lambda: poller(rates), n_pollers), (slow_reader, n_slow), (abandoner, n_abandon), (poster, n_post)):
        threads += [threading.Thread(target=f, daemon=True) for _ in range(n)]
    frames0, t0 = state()["frames"], time.time()
    for t in threads:
        t.start()
    while time.time() < t0 + length:
        time.sleep(1.0)
        memory.append(rss_mb())
    frames1, t1 = state()["frames"], time.time()
    stop.set()
    for t in threads:
        t.join(timeout=15)
    return {"explorer_fps": (frames1 - frames0) / (t1 - t0), "poller_fps": rates, "rss_mb": memory}


base = phase(1, 0, 0, 0, seconds / 2)
with lock:
    statuses.clear()
load = phase(clients, 4, 4, 4, seconds)
rss_after = rss_mb()
explorer.terminate()
explorer.wait(timeout=30)
print(f"baseline (1 poller, {seconds / 2:g} s): explorer {base['explorer_fps']:.1f} frames/s, the poller "
      f"{base['poller_fps'][0]:.1f} frames/s, RSS {max(base['rss_mb']):.0f} MB")
p = load["poller_fps"]
print(f"load ({clients} pollers + 4 slow readers + 4 abandoned long polls + 4 input posters, {seconds:g} s): explorer "
      f"{load['explorer_fps']:.1f} frames/s, pollers {min(p):.1f} .. {max(p):.1f} frames/s (median {statistics.median(p):.1f}), "
      f"RSS {min(load['rss_mb']):.0f} .. {max(load['rss_mb']):.0f} MB (after: {rss_after:.0f})")
print("answers:", dict(sorted(statuses.items(), key=lambda kv: str(kv[0]))))
ok = 500 not in statuses and max(load["rss_mb"]) < max(base["rss_mb"]) + 200 and load["explorer_fps"] > 0.5 * base["explorer_fps"]
print("ok" if ok else "FAILED")
sys.exit(0 if ok else 1)
