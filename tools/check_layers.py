#!/usr/bin/env python3
"""Each layer includes only the layers DESIGN.md lets it use.

Every include of "formation/<layer>/..." (public headers) or "<layer>/..."
(a layer's private headers under src/) in include/formation/<L>/ and src/<L>/
must name L itself or a layer L may use. The build runs this check before it
compiles any layer (CMakeLists.txt), so a forbidden include fails the build;
make test runs it too.

usage: check_layers.py [--quiet] SOURCE_DIR
"""
import os
import re
import sys

# Direct uses; what a layer may include is their transitive closure.
USES = {
    "geometry": [],
    "random": [],
    "world": ["geometry", "random"],
    "robot": ["geometry"],
    "sensing": ["world", "robot", "random"],
    "control": ["geometry"],
    "formation": ["control"],
    "plant": ["robot"],
    "sim": ["sensing", "control", "formation", "plant"],
    "scenario": ["sim"],
    "io": ["sim"],
    "render": ["sim", "io"],
    "hardware": ["plant"],
    "emulator": ["hardware", "sensing"],
    "run": ["scenario", "io", "render"],
    "study": ["run"],
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"(?:formation/)?([a-z_]+)/')


def allowed(layer):
    seen, todo = {layer}, list(USES[layer])
    while todo:
        dep = todo.pop()
        if dep not in seen:
            seen.add(dep)
            todo.extend(USES[dep])
    return seen


def main(src, quiet=False):
    problems, checked = [], 0
    for layer in USES:
        ok = allowed(layer)
        for root in (os.path.join(src, "include", "formation", layer), os.path.join(src, "src", layer)):
            for dirpath, _, files in os.walk(root):
                for name in files:
                    path = os.path.join(dirpath, name)
                    with open(path, encoding="utf-8") as f:
                        for n, line in enumerate(f, 1):
                            m = INCLUDE.match(line)
                            if m and m.group(1) in USES:
                                checked += 1
                                if m.group(1) not in ok:
                                    rel = os.path.relpath(path, src)
                                    problems.append(f"{rel}:{n}: layer '{layer}' may not include '{m.group(1)}'")
    for p in problems:
        print(p)
    if problems or not quiet:
        print(f"{checked} includes checked, {len(problems)} forbidden")
        print(f"{checked - len(problems)} passed, {len(problems)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--quiet"]
    if len(args) != 1:
        sys.exit(__doc__)
    sys.exit(main(os.path.abspath(args[0]), quiet="--quiet" in sys.argv[1:]))
