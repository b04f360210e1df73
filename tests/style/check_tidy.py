#!/usr/bin/env python3
"""Every C++ source of the library, the CLI and the Python module is clean of
the checks .clang-tidy keeps (Debian 12's clang-tidy, 14, from
scripts/install-deps.sh), compiled as the build compiles it (the build's
compile_commands.json). Lists every finding and fails on any.

usage: check_tidy.py SOURCE_DIR BUILD_DIR [JOBS]
"""
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys

FINDING = re.compile(r"^(/[^:]+):(\d+):(\d+): (warning|error): (.*)$")


def tidy(build, source):
    # GCC's own warning and LTO flags are unknown to clang: not findings.
    p = subprocess.run(["clang-tidy", "-p", build, "--quiet", "--extra-arg=-Wno-unknown-warning-option",
                        "--extra-arg=-Wno-ignored-optimization-argument", source],
                       capture_output=True, text=True, timeout=900)
    found = [m.groups() for m in map(FINDING.match, p.stdout.splitlines()) if m]
    return source, found, p.returncode


def main(src, build, jobs):
    if shutil.which("clang-tidy") is None:
        print("clang-tidy not found (scripts/install-deps.sh installs it)")
        return 1
    with open(os.path.join(build, "compile_commands.json")) as f:
        units = sorted({os.path.realpath(e["file"]) for e in json.load(f)})
    roots = tuple(os.path.join(os.path.realpath(src), d) + os.sep for d in ("src", "apps", "python"))
    units = [u for u in units if u.startswith(roots) and u.endswith(".cpp")]
    if not units:
        print(f"no sources of {src} in {build}/compile_commands.json")
        return 1
    findings = []
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for source, found, rc in pool.map(lambda u: tidy(build, u), units):
            for path, line, col, kind, what in found:
                findings.append(f"{os.path.relpath(path, src)}:{line}:{col}: {kind}: {what}")
            if rc != 0 and not found:
                findings.append(f"{os.path.relpath(source, src)}: clang-tidy exited {rc}")
    for f in sorted(set(findings)):
        print(f)
    print(f"{len(units)} sources checked, {len(set(findings))} findings")
    print(f"{len(units)} passed, {len(set(findings))} failed" if findings else f"{len(units)} passed, 0 failed")
    return 1 if findings else 0


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    sys.exit(main(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]),
                  int(sys.argv[3]) if len(sys.argv) > 3 else 2))
