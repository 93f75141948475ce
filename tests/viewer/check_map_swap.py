#!/usr/bin/python3
"""A map swap reaches the viewers: vf2_view_map_swap (a sim board whose map is swapped while a viewer
watches) against a client we did not write (python3-websockets), then its MCAP recording against @mcap/core.

  check_map_swap.py VF2_VIEW_MAP_SWAP WORKDIR
Checked: the viewer subscribed to /vf2/map and /vf2/log receives the map twice — first the thesis's
92,841 points, then the swapped-in 20,000 (counted from the PointCloud's data and point_stride) — and the
log line "map swapped (generation 2)"; the recording holds the same two maps in that order. Negative
control: the recording's check asked for a map that was never swapped (92,841 then 92,841) must fail.
"""
import asyncio
import base64
import json
import os
import struct
import subprocess
import sys

import websockets

from viewer_checks import check, failed

EXE, WORK = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))


def points_of(cloud):
    return len(base64.b64decode(cloud["data"])) // cloud["point_stride"]


async def watch(port):
    maps, logs = [], []
    async with websockets.connect(f"ws://127.0.0.1:{port}/", subprotocols=["foxglove.websocket.v1"], open_timeout=10,
                                  max_size=2**26) as ws:
        json.loads(await asyncio.wait_for(ws.recv(), 10))  # serverInfo
        adv = json.loads(await asyncio.wait_for(ws.recv(), 10))
        ids = {c["topic"]: c["id"] for c in adv["channels"]}
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": ids["/vf2/map"]},
                                                                       {"id": 2, "channelId": ids["/vf2/log"]}]}))
        try:
            while True:
                frame = await asyncio.wait_for(ws.recv(), 15)
                if isinstance(frame, str):
                    continue
                op, sub, _ts = struct.unpack_from("<BIQ", frame, 0)
                body = json.loads(frame[13:])
                if op == 1 and sub == 1:
                    maps.append(points_of(body))
                elif op == 1 and sub == 2:
                    logs.append(body["message"])
        except (websockets.exceptions.ConnectionClosed, asyncio.TimeoutError):
            pass  # the program stops its server after the swap
    return maps, logs


def main():
    os.makedirs(WORK, exist_ok=True)
    p = subprocess.Popen([EXE, WORK], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        line = p.stdout.readline().split()
        if len(line) != 2 or line[0] != "port":
            check(False, f"the program printed its port (got {line})")
            return
        maps, logs = asyncio.run(watch(int(line[1])))
        out, _ = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    print(out.strip())
    check(p.returncode == 0, f"vf2_view_map_swap exited with {p.returncode}")
    check(maps == [92841, 20000], f"the viewer received the map on subscription and again on the swap: {maps} points")
    check(any("map swapped (generation 2)" in l for l in logs), f"the log channel says the map was swapped ({len(logs)} lines)")
    rc = subprocess.run(["node", os.path.join(HERE, "node", "check_mcap.mjs"), "swap", os.path.join(WORK, "swap.mcap"), "92841", "20000"])
    check(rc.returncode == 0, "the recording holds both maps in order (@mcap/core)")
    # Negative control: the same reader asked for a recording whose map was never swapped must fail.
    rc = subprocess.run(["node", os.path.join(HERE, "node", "check_mcap.mjs"), "swap", os.path.join(WORK, "swap.mcap"), "92841", "92841"],
                        stdout=subprocess.DEVNULL)
    check(rc.returncode == 1, f"negative control: the check of an unswapped map (92841 -> 92841) fails (exit {rc.returncode})")


main()
sys.exit(1 if failed else 0)
