#!/usr/bin/python3
"""vf2d's viewer server checked by a client we did not write (python3-websockets, Debian) and raw sockets:
the Foxglove WebSocket protocol v1 frames, the HTTP side, and every refusal. Starts the sim board itself
(ibeam-blast --quick --realtime) and stops it at the end.

  check_protocol.py VF2D WORKDIR
Exit 0 when every check holds; each check prints ok/FAIL.
"""
import asyncio
import base64
import json
import os
import signal
import socket
import struct
import subprocess
import sys
import time
import urllib.error
import urllib.request

import websockets

from viewer_checks import check, failed, free_port  # noqa: E402 (beside this script)

VF2D, WORK = sys.argv[1], sys.argv[2]


def start(port, *extra, realtime=True):
    os.makedirs(WORK, exist_ok=True)
    args = [VF2D, "--board", "sim", "--scenario", "ibeam-blast", "--quick", "--no-status", "--view-port", str(port),
            "--out", os.path.join(WORK, f"run-{port}")] + (["--realtime"] if realtime else []) + list(extra)
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    line = p.stdout.readline()  # "vf2d: operator view at http://..."
    return p, line


def http(port, path="/", method="GET", headers=None):
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", method=method, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=5) as r:
            return r.status, r.headers.get("Content-Type", ""), r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type", ""), e.read()


def parse_message(frame):
    """opcode 0x01, u32 subscription id, u64 timestamp ns, payload (little-endian)."""
    op, sub, ts = struct.unpack_from("<BIQ", frame, 0)
    return op, sub, ts, frame[13:]


async def protocol(port):
    uri = f"ws://127.0.0.1:{port}/"
    # A client without the subprotocol is refused.
    try:
        async with websockets.connect(uri, open_timeout=5):
            check(False, "a WebSocket without subprotocol foxglove.websocket.v1 is refused")
    except websockets.exceptions.InvalidStatusCode as e:
        check(e.status_code == 400, f"a WebSocket without subprotocol foxglove.websocket.v1 is refused (HTTP {e.status_code})")
    # A foreign page's Origin is refused.
    try:
        async with websockets.connect(uri, subprotocols=["foxglove.websocket.v1"], origin="http://evil.example", open_timeout=5):
            check(False, "a WebSocket from a foreign Origin is refused")
    except websockets.exceptions.InvalidStatusCode as e:
        check(e.status_code == 403, f"a WebSocket from a foreign Origin is refused (HTTP {e.status_code})")

    async with websockets.connect(uri, subprotocols=["foxglove.websocket.v1"], open_timeout=5, max_size=2**26) as ws:
        check(ws.subprotocol == "foxglove.websocket.v1", f"subprotocol negotiated: {ws.subprotocol}")
        info = json.loads(await asyncio.wait_for(ws.recv(), 5))
        check(info.get("op") == "serverInfo", "the first message is serverInfo")
        check(info.get("capabilities") == [], f"serverInfo capabilities {info.get('capabilities')} (read-only: none)")
        adv = json.loads(await asyncio.wait_for(ws.recv(), 5))
        check(adv.get("op") == "advertise", "the second message is advertise")
        chans = {c["topic"]: c for c in adv.get("channels", [])}
        keys_ok = all(set(c) == {"id", "topic", "encoding", "schemaName", "schema", "schemaEncoding"} for c in chans.values())
        check(keys_ok, "every channel has exactly id, topic, encoding, schemaName, schema, schemaEncoding")
        want = {"/vf2/tf": "foxglove.FrameTransforms", "/vf2/scene": "foxglove.SceneUpdate", "/vf2/map": "foxglove.PointCloud",
                "/vf2/log": "foxglove.Log", "/vf2/state": "vf2.State", "/vf2/timing": "vf2.Timing", "/vf2/haptic": "vf2.HapticForce",
                "/vf2/coverage": "foxglove.PointCloud"}
        check({t: c["schemaName"] for t, c in chans.items()} == want, f"channels and schema names {sorted(chans)}")
        check(all(c["encoding"] == "json" and c["schemaEncoding"] == "jsonschema" and json.loads(c["schema"])["title"] == c["schemaName"]
                  for c in chans.values()), "json encoding with jsonschema schemas titled by their names")

        # Subscribe: state as 7, map as 9.
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": chans["/vf2/state"]["id"]},
                                                                        {"id": 9, "channelId": chans["/vf2/map"]["id"]}]}))
        got = {}
        t_end = time.monotonic() + 3.0
        first_ts = None
        while time.monotonic() < t_end:
            m = await asyncio.wait_for(ws.recv(), 5)
            check(isinstance(m, bytes), "message data arrives in binary frames") if not got else None
            op, sub, ts, payload = parse_message(m)
            got.setdefault(sub, []).append((op, ts, payload))
        check(set(got) == {7, 9}, f"messages on subscriptions {sorted(got)} only")
        check(all(op == 0x01 for msgs in got.values() for op, _, _ in msgs), "every binary frame has opcode 0x01")
        states = [json.loads(p) for _, _, p in got.get(7, [])]
        check(len(states) > 0 and all("state" in s and "estop" in s for s in states), f"{len(states)} vf2.State messages")
        check(len(states) <= 3 * 30 + 5, f"state messages throttled to the 30 Hz default ({len(states)} in 3 s)")
        ts = [t for _, t, _ in got.get(7, [])]
        check(ts == sorted(ts) and ts[0] > 0, "timestamps (u64 ns, little-endian) increase")
        maps = got.get(9, [])
        check(len(maps) == 1, f"the map is sent once on subscription ({len(maps)} message(s))")
        if maps:
            pc = json.loads(maps[0][2])
            raw = base64.b64decode(pc["data"])
            n = len(raw) // pc["point_stride"]
            check(pc["point_stride"] == 12 and len(raw) % 12 == 0 and n > 1000, f"the map point cloud: {n} points of 3 float32")
            x, y, z = struct.unpack_from("<fff", raw, 0)
            check(all(abs(v) < 100 for v in (x, y, z)), f"first point ({x:.3f}, {y:.3f}, {z:.3f}) m")

        # Unsubscribe from state: nothing more on 7 after the in-flight frames.
        await ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": [7]}))
        try:  # frames sent before the server read the unsubscribe: read and discard for 1 s
            t_end = time.monotonic() + 1.0
            while time.monotonic() < t_end:
                await asyncio.wait_for(ws.recv(), 1.0)
        except asyncio.TimeoutError:
            pass
        late = 0
        try:
            while True:
                m = await asyncio.wait_for(ws.recv(), 1.0)
                if isinstance(m, bytes) and parse_message(m)[1] == 7:
                    late += 1
        except asyncio.TimeoutError:
            pass
        check(late == 0, f"after unsubscribe no state message arrives ({late})")

        # Read-only: a client advertise, a service call and a binary publish are each refused with a status.
        for req in ({"op": "advertise", "channels": [{"id": 1, "topic": "/cmd", "encoding": "json", "schemaName": "x"}]},
                    {"op": "callService", "serviceId": 1, "callId": 1, "encoding": "json"},
                    {"op": "setParameters", "parameters": [{"name": "k", "value": 1}]}):
            await ws.send(json.dumps(req))
            st = json.loads(await asyncio.wait_for(ws.recv(), 5))
            check(st.get("op") == "status" and st.get("level") == 2 and f"'{req['op']}' refused" in st.get("message", ""),
                  f"client {req['op']} refused: {st.get('message')}")
        await ws.send(b"\x01\x01\x00\x00\x00{}")
        st = json.loads(await asyncio.wait_for(ws.recv(), 5))
        check(st.get("op") == "status" and "read-only" in st.get("message", ""), f"client binary publish refused: {st.get('message')}")


def slow_client(port):
    """A client that subscribes to everything and never reads: it must be dropped, not buffered forever."""
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
    head = b""
    while b"\r\n\r\n" not in head:
        head += s.recv(1)
    check(head.startswith(b"HTTP/1.1 101"), "raw client: handshake 101")
    subs = [{"id": i, "channelId": i} for i in range(1, 8)]
    payload = json.dumps({"op": "subscribe", "subscriptions": subs}).encode()
    mask = os.urandom(4)
    frame = bytes([0x81, 0x80 | 126]) + struct.pack(">H", len(payload)) + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
    s.sendall(frame)
    return s


def main():
    port = free_port()
    p, line = start(port, "--view-queue-kib", "256")
    check(f"http://127.0.0.1:{port}/" in line, f"vf2d prints the page URL: {line.strip()}")
    try:
        st, ctype, body = http(port, "/")
        check(st == 200 and ctype.startswith("text/html") and b"/app.js" in body, f"GET / serves the page ({st}, {ctype})")
        st, ctype, body = http(port, "/three/build/three.module.js")
        check(st == 200 and b"REVISION" in body, f"GET three.js from libjs-three ({st}, {len(body)} bytes)")
        st, _, body = http(port, "/", method="POST")
        check(st == 405, f"POST refused: {st} {body.decode().strip()}")
        st, _, body = http(port, "/", headers={"Origin": "http://evil.example"})
        check(st == 403, f"a foreign Origin refused: {st} {body.decode().strip()}")
        st, _, _ = http(port, "/", headers={"Origin": f"http://127.0.0.1:{port}"})
        check(st == 200, f"the server's own Origin accepted: {st}")
        st, _, body = http(port, "/../../etc/passwd")
        check(st == 404, f"a path outside the page refused: {st} {body.decode().strip()}")
        slow = slow_client(port)
        asyncio.run(protocol(port))
        time.sleep(9)  # the slow client's queue fills (256 KiB + the kernel's), then 5 s full → dropped
        slow.close()
    finally:
        p.send_signal(signal.SIGTERM)
        out, _ = p.communicate(timeout=60)
    viewer = [l for l in out.splitlines() if l.strip().startswith("viewer")]
    print("\n".join(viewer))
    dropped = int(viewer[0].split("dropped (slow clients), ")[1].split()[0]) if viewer else -1
    check(dropped >= 1, f"the client that never reads was disconnected ({dropped} client(s) dropped)")

    # Beyond loopback only with a token.
    r = subprocess.run([VF2D, "--board", "sim", "--scenario", "ibeam-blast", "--quick", "--no-status", "--view-port", str(free_port()),
                        "--view-bind", "0.0.0.0", "--out", os.path.join(WORK, "no-token")], capture_output=True, text=True, timeout=60)
    check(r.returncode == 1 and "only with a token" in r.stderr, f"--view-bind 0.0.0.0 without a token refused: {r.stderr.strip()}")
    port = free_port()
    p, line = start(port, "--view-token", "s3cret", realtime=False)
    try:
        st, _, body = http(port, "/")
        check(st == 401, f"with a token configured, a request without it is refused: {st} {body.decode().strip()}")
        st, _, _ = http(port, "/?token=wrong")
        check(st == 401, f"a wrong token is refused: {st}")
        st, _, _ = http(port, "/?token=s3cret")
        check(st == 200, f"the right token is accepted: {st}")
        st, _, _ = http(port, "/", headers={"Authorization": "Bearer s3cret"})
        check(st == 200, f"the token as a bearer header is accepted: {st}")
    finally:
        p.send_signal(signal.SIGTERM)
        p.communicate(timeout=60)
    print(f"{len(failed)} check(s) failed" if failed else "all checks hold")
    return 1 if failed else 0


sys.exit(main())
