#!/usr/bin/env python3
"""Writes the seed corpora tests/fuzz/corpus/<target>/ (run from anywhere; idempotent).

Small valid and invalid examples per target. The protocol frames, Falcon packets, map files and bundles
are built here from their published layouts (hal/*.hpp, boards/common/*.hpp); the point clouds and the
configuration are the repository's own fixtures, prefixed with the selector byte the entry expects."""
import hashlib, os, struct, pathlib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
OUT = HERE / "corpus"

def put(target, name, data):
    d = OUT / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())

# --- line protocol ------------------------------------------------------------------------------
def frame(body):
    x = 0
    for c in body.encode():
        x ^= c
    return "$%s*%02X\r" % (body, x)
def joints(vals):
    return ",".join("%+08.3f" % v for v in vals)
J = frame("J,00042," + joints([0, -12.5, 90, 359.999, -360, 1.234]))
S = frame("S,00042," + joints([0, -12.5, 90, 1, 2, 3]) + ",0015")
put("line_protocol", "joint", J)
put("line_protocol", "query", frame("Q,00001"))
put("line_protocol", "hold", frame("H,99999"))
put("line_protocol", "speed", frame("V,00007,050"))
put("line_protocol", "state", S)
put("line_protocol", "error", frame("E,00008,84204051"))
put("line_protocol", "ack", frame("A,00009"))
put("line_protocol", "bad_checksum", J[:-3] + "00\r")
put("line_protocol", "lf_terminated", frame("Q,00001")[:-1] + "\n")
put("line_protocol", "stream_garbage", "xx$J,1" + frame("Q,00002") + "\x00\xff" + S + "$" * 100 + "\r")

# --- Falcon -------------------------------------------------------------------------------------
def packet(words, status, pad=0x41):
    b = [ord("<")]
    for w in words:
        w &= 0xFFFF
        b += [0x41 + ((w >> (4 * i)) & 0xF) for i in range(4)]
    return bytes(b + [status, pad, ord(">")])
put("falcon_protocol", "host", packet([100, -200, 3000], 0x41 + 0x02))
put("falcon_protocol", "device", packet([-1, 0, 32767], 0x41 + 0x71, 0x45))
put("falcon_protocol", "bad_nibble", packet([0, 0, 0], 0x41)[:5] + b"\x20" + packet([0, 0, 0], 0x41)[6:])
put("falcon_protocol", "stream", b"\x00<AB" + packet([1, 2, 3], 0x41) + b">>" + packet([4, 5, 6], 0x80)[:9]
    + packet([7, 8, 9], 0x42))

# --- CANopen (15-byte steps: id u32, flags, dlc, 8 data, action) -----------------------------
def step(cob, data, flags=0, dlc=None, action=0x10):
    data = bytes(data)
    return struct.pack("<IBB", cob, flags, len(data) if dlc is None else dlc) + data.ljust(8, b"\0") + bytes([action])
boot = step(0x710, [0x00])
oper = step(0x710, [0x05], action=0x50)
tpdo = step(0x190, [0x03], action=0x50)
put("canopen", "healthy_node", boot + oper + tpdo + step(0, [], action=0x01 | 0x0C) + oper + tpdo + step(0, [], action=0x02))
put("canopen", "emcy_and_reset", oper + tpdo + step(0x090, [0x30, 0x81, 0x11, 1, 2, 3, 4, 5]) +
    step(0x090, [0, 0, 0, 0, 0, 0, 0, 0]) + step(0, [], action=0x02))
put("canopen", "malformed", oper + step(0x190, [0x07]) + step(0x190, [0x01, 0x00]) + step(0x710, [0x05], flags=2))
put("canopen", "nmt_and_errors", step(0x000, [0x01, 0x10]) + step(0x040, [0] * 8, flags=4) + step(0x12345678, [1], flags=1))

# --- configuration ------------------------------------------------------------------------------
vm = (ROOT / "config" / "vm6083.toml").read_bytes()
put("config", "vm6083", vm)
put("config", "empty", b"")
put("config", "syntax_error", b"[robot\nx = = 1\n")
put("config", "unknown_key", b"[safety_io]\nnode_id = 200\nbogus = true\n")
put("config", "bad_types", b"[falcon]\nrate_hz = \"fast\"\n[robot_link]\nbaud = -1\n")

# --- point importers (byte 0: 0 PCD, 1 PLY, 2 XYZ; bit 2 = millimetres) ----------------------------
fx = ROOT / "tests" / "board_common" / "fixtures"
sel = {"pcd": 0, "ply": 1, "xyz": 2, "csv": 2}
for f in sorted(fx.iterdir()):
    ext = f.suffix[1:]
    if ext in sel and f.stat().st_size < 8192:
        put("point_import", f.name.replace(".", "_"), bytes([sel[ext]]) + f.read_bytes())

# --- map files (byte 0 bit 0: recompute the header hash) ----------------------------------------
def map_file(points, down=0.0, index=0.1):
    mn = [min(p[i] for p in points) for i in range(3)] if points else [0.0] * 3
    mx = [max(p[i] for p in points) for i in range(3)] if points else [0.0] * 3
    head = b"VF2MAP\x1a\n" + struct.pack("<IIIIQ", 1, 0x0A0B0C0D, 96, 0, len(points))
    head += struct.pack("<3f3fff", *mn, *mx, down, index)
    body = b"".join(struct.pack("<3f", *p) for p in points)
    # bounds are compared as float32: round them through float32 like the points
    h = hashlib.blake2b(head + body, digest_size=32).digest()
    return head + h + body
pts = [(0.5, -1.0, 0.25), (1.0, 2.0, 3.0), (-0.5, 0.0, 0.0)]
put("map_file", "three_points", b"\x00" + map_file(pts))
put("map_file", "empty_map", b"\x00" + map_file([]))
put("map_file", "downsampled", b"\x00" + map_file(pts, 0.02, 0.1))
m = bytearray(map_file(pts)); m[100] ^= 0xFF
put("map_file", "bad_hash", b"\x00" + bytes(m))
put("map_file", "rehash_bad_bounds", b"\x01" + map_file(pts)[:32] + b"\0" * 12 + map_file(pts)[44:])
put("map_file", "truncated", b"\x01" + map_file(pts)[:-5])

# --- bundles and the store (mode, u16 len A, A, u16 len B, B, record) ----------------------------
def checksummed(text):
    return text + "checksum: blake2b-256:" + hashlib.blake2b(text.encode(), digest_size=32).hexdigest() + "\n"
def bundle(toml, map_hash=None, sig="none"):
    t = "vf2-bundle 1\n"
    t += "map-hash: " + ("blake2b-256:" + map_hash if map_hash else "none") + "\n"
    t += "config-bytes: %d\n" % len(toml.encode()) + toml + "\n"
    t += "signature: " + sig + "\n"
    return checksummed(t)
def record(slot, gen, reason):
    return checksummed("vf2-store-record 1\nactive: %s\ngeneration: %d\nreason: %s\n" % (slot, gen, reason))
def store(mode, a, b, rec):
    a, b, rec = a.encode(), b.encode(), rec.encode()
    return bytes([mode]) + struct.pack("<H", len(a)) + a + struct.pack("<H", len(b)) + b + rec
good = bundle(vm.decode())
small = bundle("[safety_io]\nnode_id = 16\n", "ab" * 32)
put("flash_store", "a_active", store(0, good, small, record("A", 3, "flashed by fuzz")))
put("flash_store", "b_active_fallback", store(0, good, small[:-10], record("B", 4, "rollback")))
put("flash_store", "signed_policy", store(4, good, bundle("x = 1\n", None, "ed25519:" + "0" * 16 + ":" + "1" * 128),
                                          record("B", 1, "")))
put("flash_store", "fixup_mode", store(3, bundle("[robot\n"), "vf2-bundle 1\nchecksum: x\n", "vf2-store-record 1\nchecksum: y\n"))
put("flash_store", "empty", b"")
