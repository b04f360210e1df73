#!/usr/bin/env python3
"""Every C++ source of the project is as .clang-format lays it out.

Runs clang-format (Debian 12's, 14, from scripts/install-deps.sh) in
dry-run mode over the .cpp and .hpp files under apps/, bench/, examples/, python/,
include/, src/ and tests/, and lists those it would change, with the
first lines it would change. Fix with: clang-format -i FILE...

usage: check_format.py SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys

ROOTS = ("apps", "bench", "examples", "include", "python", "src", "tests")


def sources(src):
    for root in ROOTS:
        for dirpath, dirnames, files in os.walk(os.path.join(src, root)):
            dirnames[:] = [d for d in dirnames if d not in ("node_modules", "__pycache__")]
            for name in sorted(files):
                if name.endswith((".cpp", ".hpp")):
                    yield os.path.join(dirpath, name)


def main(src):
    tool = shutil.which("clang-format")
    if tool is None:
        print("clang-format not found: scripts/install-deps.sh installs it")
        return 1
    files = list(sources(src))
    bad = []
    for f in files:
        p = subprocess.run([tool, "--style=file", "--dry-run", "-Werror", f], capture_output=True, text=True,
                           cwd=src)
        if p.returncode != 0:
            bad.append(f)
            print(os.path.relpath(f, src))
            for line in p.stderr.splitlines()[:6]:
                print("   ", line)
    print(f"{len(files)} files checked, {len(bad)} not formatted")
    print(f"{len(files) - len(bad)} passed, {len(bad)} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(os.path.abspath(sys.argv[1])))
