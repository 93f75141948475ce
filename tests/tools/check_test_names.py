#!/usr/bin/env python3
"""No Catch2 test name may contain ';': catch_discover_tests hands the names to CTest as a CMake list, which
splits them there, so the case runs under two broken names and both fail (it happened twice).

usage: check_test_names.py TESTS_DIR
"""
import pathlib
import re
import sys

bad = []
for path in sorted(pathlib.Path(sys.argv[1]).rglob("*.cpp")):
    for n, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        for name in re.findall(r'(?:TEST_CASE|SCENARIO)\(\s*"((?:[^"\\]|\\.)*)"', line):
            if ";" in name:
                bad.append("%s:%d: %s" % (path, n, name))
for b in bad:
    print("test name with ';': " + b)
print("%d test name(s) with ';'" % len(bad))
sys.exit(1 if bad else 0)
