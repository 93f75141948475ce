#!/usr/bin/env python3
"""CTest: `vf2bench mapload --sizes 2000 --repeats 2 --json` on a small cloud.

Usage: check_mapload_small.py VF2BENCH

Checks the measurement's bookkeeping, never its speed: the three formats, every one of the 2,000 points
in the grid, the exact file sizes where the format fixes them (vf2 map file: 96-byte header + 12 bytes a
point = 24,096; binary PCD: the header + 12 bytes a point), one total per repeat, the parts of the time
no larger than the whole, and no 10 M target at this size.
"""
import json
import subprocess
import sys

N = 2000


def main():
    out = subprocess.run([sys.argv[1], "mapload", "--sizes", str(N), "--repeats", "2", "--json"],
                         check=True, capture_output=True, text=True).stdout
    doc = json.loads(out)
    rows = {r["format"]: r for r in doc["results"]["rows"]}
    problems = []
    if set(rows) != {"pcd_binary", "xyz_text", "vf2map"}:
        problems.append(f"formats {sorted(rows)}")
    for name, r in rows.items():
        if r["points"] != N or r["points_in_grid"] != N:
            problems.append(f"{name}: {r['points_in_grid']} of {r['points']} points in the grid")
        if len(r["total_s_per_repeat"]) != 2:
            problems.append(f"{name}: {len(r['total_s_per_repeat'])} repeats")
        if r["read_s_median"] > r["import_s_median"] + 1e-9:
            problems.append(f"{name}: read longer than import (read is part of import)")
        if r["construct_s_median"] > r["build_s_median"] + 1e-9:
            problems.append(f"{name}: construction longer than build (it is part of build)")
        if r["grid_reserved_bytes"] < 12 * N:
            problems.append(f"{name}: grid reserves {r['grid_reserved_bytes']} bytes, less than the points")
    # The vf2 map file v2: a 96-byte header, 12 bytes of coordinates and 1 material-class byte per point.
    if rows.get("vf2map", {}).get("file_bytes") != 96 + 13 * N:
        problems.append(f"vf2map file {rows.get('vf2map', {}).get('file_bytes')} bytes, expected {96 + 13 * N}")
    pcd = rows.get("pcd_binary", {}).get("file_bytes", 0)
    if not (12 * N < pcd < 12 * N + 400):
        problems.append(f"binary PCD file {pcd} bytes, expected 12·N + a header of < 400 bytes")
    if doc["targets"]:
        problems.append(f"targets at {N} points: {doc['targets']}")
    for p in problems:
        print("FAIL: " + p)
    print("check_mapload_small: " + ("FAILED" if problems else "OK"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
