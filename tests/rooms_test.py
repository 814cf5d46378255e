#!/usr/bin/env python3
"""The rooms of server/ (docs/DESIGN.md "The rooms of server/") keep their direction.

Sources: a file of a room includes public headers (srblab/<room>/...) only of its own room and
the rooms below it, no "../" path into another folder, and httplib.h only in http/ and cli/.
Binaries: the store's, the jobs' and the pages' test executables (given as room=path) have no
libcpp-httplib among their NEEDED libraries (readelf -d), so a store test runs without HTTP.

Usage: rooms_test.py <server dir> store=<binary> jobs=<binary> web=<binary>
"""
import pathlib
import re
import subprocess
import sys

# Which rooms' public headers each room may include (itself included).
MAY_INCLUDE = {
    "store": {"store"},
    "jobs": {"store", "jobs"},
    "web": {"web"},
    "http": {"store", "jobs", "web", "http"},
    "cli": {"store", "jobs", "web", "http", "cli"},
}
HTTPLIB_ROOMS = {"http", "cli"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)


def check_sources(server: pathlib.Path) -> list[str]:
    failures = []
    seen = 0
    for room, allowed in MAY_INCLUDE.items():
        for path in sorted((server / room).rglob("*")):
            if path.suffix not in (".h", ".cc"):
                continue
            seen += 1
            for header in INCLUDE.findall(path.read_text(encoding="utf-8")):
                where = f"{path.relative_to(server)}: #include {header}"
                if header.startswith("../"):
                    failures.append(f"{where}: a path out of its folder")
                m = re.match(r"srblab/(store|jobs|web|http|cli|server)/", header)
                if m and m.group(1) not in allowed:
                    failures.append(f"{where}: {room}/ may include only {sorted(allowed)}")
                if header == "httplib.h" and room not in HTTPLIB_ROOMS:
                    failures.append(f"{where}: httplib only in {sorted(HTTPLIB_ROOMS)}")
    if seen < 40:
        failures.append(f"only {seen} sources found under {server}: wrong directory?")
    return failures


def check_binaries(binaries: dict[str, str]) -> list[str]:
    failures = []
    for room, binary in binaries.items():
        out = subprocess.run(["readelf", "-d", binary], check=True, capture_output=True,
                             text=True).stdout
        needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)
        if not needed:
            failures.append(f"{room}: no NEEDED entries read from {binary}")
        for lib in needed:
            if "httplib" in lib:
                failures.append(f"{room}: {binary} loads {lib}")
        print(f"{room}: {len(needed)} libraries, none of them httplib" if not any(
            "httplib" in lib for lib in needed) else f"{room}: loads httplib")
    return failures


def main() -> int:
    server = pathlib.Path(sys.argv[1])
    binaries = dict(arg.split("=", 1) for arg in sys.argv[2:])
    failures = check_sources(server) + check_binaries(binaries)
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
