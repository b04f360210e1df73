"""What the golden tests share: writing a file of recorded results, and the
command line (FORMATION_CLI SOURCE_DIR [--update])."""
import json
import os
import sys
import unittest


def write_expected(path, results):
    """The recorded results, sorted, as the tests read them back."""
    with open(path, "w") as f:
        json.dump(results, f, indent=2, sort_keys=True)
        f.write("\n")
    print(f"wrote {path}")


def main(argv, set_paths, update):
    """set_paths(cli, src, check) with the paths the arguments give; then,
    with --update, update() and exit, else run the module's tests."""
    cli, src = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    check = os.path.join(src, "tools", "check_run.py")
    set_paths(cli, src, check)
    if "--update" in argv[3:]:
        update()
        sys.exit(0)
    if not os.path.exists(check):
        sys.exit(f"{os.path.basename(argv[0])}: {check} not found")
    unittest.main(argv=[argv[0], "-v"])
