#!/usr/bin/env python3
"""vf2ctl ports --json: exit 0, a JSON array, every entry with the documented keys and types."""
import json
import subprocess
import sys

out = subprocess.run([sys.argv[1], "ports", "--json"], capture_output=True, text=True)
if out.returncode != 0:
    sys.exit(f"exit code {out.returncode}: {out.stderr}")
ports = json.loads(out.stdout)
if not isinstance(ports, list):
    sys.exit("not a JSON array")
keys = {"name": str, "description": str, "transport": str, "manufacturer": str, "product": str,
        "serial_number": str, "ftdi": bool, "usb_serial_adapter": bool, "likely_denso": bool,
        "likely_falcon": bool, "note": str}
for p in ports:
    for k, t in keys.items():
        if not isinstance(p.get(k), t):
            sys.exit(f"{p.get('name')}: key {k} missing or not {t.__name__}")
    for k in ("usb_vid", "usb_pid"):
        v = p.get(k, "absent")
        if not (v is None or (isinstance(v, str) and len(v) == 4 and int(v, 16) >= 0)):
            sys.exit(f"{p['name']}: {k} = {v!r} is neither null nor 4 hex digits")
    if p["transport"] == "usb" and p["usb_vid"] is None:
        sys.exit(f"{p['name']}: USB port without VID")
print(f"{len(ports)} port(s) OK")
