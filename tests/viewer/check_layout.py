#!/usr/bin/python3
"""The shipped Foxglove/Lichtblick layout (tools/viewer/layouts/vf2-operator.json) against what those tools
expect and what vf2d really serves — as far as can be checked without a display here.

  check_layout.py VF2D LAYOUT WORKDIR
Checked: the layout file's shape (Lichtblick's LayoutData: configById, globalVariables, userNodes,
playbackConfig, layout — a mosaic tree of {direction row|column, first, second, splitPercentage}); every
leaf of the tree is a configured panel and every configured panel is in the tree; every panel type (the id
before "!") is one of Lichtblick's built-in panel types; Plot paths have {value, enabled, timestampMethod
receiveTime|headerStamp}. Then against a running sim board (python3-websockets): every topic the layout
names is advertised, every Plot message path resolves in a message received on its topic, and the 3D
panel's frame is one the /vf2/tf transforms name. Negative control: the same checks on a copy of the
layout with one topic misspelt and one plot path misnamed must report both.
"""
import asyncio
import copy
import json
import os
import re
import signal
import struct
import subprocess
import sys

import websockets

from viewer_checks import check, failed, free_port

VF2D, LAYOUT, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
# Lichtblick's built-in panel types (packages/suite-base/src/panels/index.ts) — the names a layout uses.
PANEL_TYPES = {"3D", "DiagnosticStatusPanel", "DiagnosticSummary", "Image", "Indicator", "Gauge", "Teleop", "map", "PieChart",
               "Parameters", "Plot", "Publish", "CallService", "RawMessages", "RosOut", "StateTransitions", "Table", "TopicGraph",
               "SourceInfo", "GlobalVariableSliderPanel", "NodePlayground", "Tab", "PlaybackPerformance"}


def leaves(node, problems, where="layout"):
    if isinstance(node, str):
        return [node]
    if not isinstance(node, dict) or node.get("direction") not in ("row", "column") or "first" not in node or "second" not in node:
        problems.append(f"{where}: not a panel id nor a {{direction, first, second}} split: {json.dumps(node)[:80]}")
        return []
    sp = node.get("splitPercentage", 50)
    if not isinstance(sp, (int, float)) or not 0 < sp < 100:
        problems.append(f"{where}: splitPercentage {sp} not in (0, 100)")
    return leaves(node["first"], problems, where + ".first") + leaves(node["second"], problems, where + ".second")


def topics_of(panel_id, cfg):
    """(topic or message path, what) pairs a panel refers to."""
    kind = panel_id.split("!")[0]
    refs = []
    if kind == "3D":
        refs += [(t, f"{panel_id} topic") for t in cfg.get("topics", {})]
    elif kind == "Plot":
        refs += [(p.get("value", ""), f"{panel_id} path") for p in cfg.get("paths", [])]
    elif kind == "RawMessages":
        refs.append((cfg.get("topicPath", ""), f"{panel_id} topicPath"))
    elif kind == "RosOut":
        refs.append((cfg.get("topicToRender", ""), f"{panel_id} topicToRender"))
    return refs


def resolve(message, path):
    """A Foxglove message path's field part (".a[0].b") in a decoded JSON message; (found, value)."""
    value = message
    for name, index in re.findall(r"\.([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?", path):
        if not isinstance(value, dict) or name not in value:
            return False, None
        value = value[name]
        if index:
            if not isinstance(value, list) or int(index) >= len(value):
                return False, None
            value = value[int(index)]
    return True, value


def layout_problems(layout, advertised, samples, frames):
    problems = []
    for key, kind in (("configById", dict), ("globalVariables", dict), ("userNodes", dict), ("playbackConfig", dict), ("layout", (dict, str))):
        if not isinstance(layout.get(key), kind):
            problems.append(f"top-level {key} missing or not a {kind}")
    configs = layout.get("configById", {})
    tree = leaves(layout.get("layout"), problems)
    if sorted(tree) != sorted(configs):
        problems.append(f"panels in the tree {sorted(tree)} != configured panels {sorted(configs)}")
    for pid, cfg in configs.items():
        if pid.split("!")[0] not in PANEL_TYPES:
            problems.append(f"{pid}: panel type {pid.split('!')[0]!r} is not a Lichtblick built-in")
        if pid.startswith("Plot!"):
            for p in cfg.get("paths", []):
                if not (isinstance(p.get("value"), str) and isinstance(p.get("enabled"), bool) and p.get("timestampMethod") in ("receiveTime", "headerStamp")):
                    problems.append(f"{pid}: path {p} lacks value/enabled/timestampMethod")
        for ref, what in topics_of(pid, cfg):
            topic = next((t for t in sorted(advertised, key=len, reverse=True) if ref == t or ref.startswith(t + ".")), None)
            if topic is None:
                problems.append(f"{what} {ref!r}: no such advertised topic")
                continue
            if ref != topic:
                if topic not in samples:
                    problems.append(f"{what} {ref!r}: no message received on {topic}")
                    continue
                found, value = resolve(samples[topic], ref[len(topic):])
                if not found:
                    problems.append(f"{what} {ref!r}: the field is not in the {topic} message")
                elif value is not None and not isinstance(value, (int, float)):
                    problems.append(f"{what} {ref!r}: not a number ({type(value).__name__})")
        if pid.startswith("3D!"):
            for frame in {cfg.get("followTf")} | {l.get("frameId") for l in cfg.get("layers", {}).values()} - {None}:
                if frame is not None and frame not in frames:
                    problems.append(f"{pid}: frame {frame!r} is not one of the /vf2/tf frames")
    return problems


async def gather(port):
    async with websockets.connect(f"ws://127.0.0.1:{port}/", subprotocols=["foxglove.websocket.v1"], open_timeout=10, max_size=2**26) as ws:
        json.loads(await asyncio.wait_for(ws.recv(), 10))  # serverInfo
        adv = json.loads(await asyncio.wait_for(ws.recv(), 10))
        channels = {c["id"]: c["topic"] for c in adv["channels"]}
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": i, "channelId": i} for i in channels]}))
        samples = {}
        # The newest message per topic, once the arm is in teleoperation (clearances measured) or after 20 s.
        loop = asyncio.get_running_loop()
        end = loop.time() + 20
        while loop.time() < end and not (len(samples) == len(channels) and "Teleop" in json.dumps(samples.get("/vf2/state", {}))):
            frame = await asyncio.wait_for(ws.recv(), 10)
            if isinstance(frame, bytes) and frame[0] == 1:
                _op, sub, _ts = struct.unpack_from("<BIQ", frame, 0)
                samples[channels[sub]] = json.loads(frame[13:])
        return set(channels.values()), samples


def main():
    with open(LAYOUT, encoding="utf-8") as f:
        layout = json.load(f)
    os.makedirs(WORK, exist_ok=True)
    port = free_port()
    p = subprocess.Popen([VF2D, "--board", "sim", "--scenario", "ibeam-blast", "--quick", "--no-status", "--realtime", "--view-port", str(port),
                          "--out", os.path.join(WORK, "run")], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        p.stdout.readline()  # "vf2d: operator view at ..."
        advertised, samples = asyncio.run(gather(port))
    finally:
        p.send_signal(signal.SIGINT)
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    check(len(samples) == len(advertised), f"a message on every advertised topic ({sorted(samples)})")
    frames = {t.get("parent_frame_id") for t in samples.get("/vf2/tf", {}).get("transforms", [])} | \
             {t.get("child_frame_id") for t in samples.get("/vf2/tf", {}).get("transforms", [])}
    problems = layout_problems(layout, advertised, samples, frames)
    for pr in problems:
        print("     " + pr)
    refs = sum(len(topics_of(pid, cfg)) for pid, cfg in layout.get("configById", {}).items())
    check(not problems, f"the layout: {len(layout.get('configById', {}))} panels, {refs} topics/paths, all advertised and resolving")
    bad = copy.deepcopy(layout)
    bad["configById"]["RawMessages!state"]["topicPath"] = "/vf2/stat"
    bad["configById"]["Plot!force"]["paths"][0]["value"] = "/vf2/haptic.norm_newton"
    found = layout_problems(bad, advertised, samples, frames)
    check(any("/vf2/stat" in x for x in found) and any("norm_newton" in x for x in found),
          f"negative control: a misspelt topic and a misnamed path are both reported ({len(found)} problems)")


main()
sys.exit(1 if failed else 0)
