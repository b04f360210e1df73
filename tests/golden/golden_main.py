"""What the golden tests share: writing a file of recorded results, and the
command line (FORMATION_CLI SOURCE_DIR [--update]) that fills PATHS."""
import json
import os
import sys
import types
import unittest

# The CLI under test, the source tree and its run checker: filled by main()
# before any test runs.
PATHS = types.SimpleNamespace(cli=None, src=None, check=None)


def write_expected(path, results):
    """The recorded results, sorted, as the tests read them back."""
    with open(path, "w") as f:
        json.dump(results, f, indent=2, sort_keys=True)
        f.write("\n")
    print(f"wrote {path}")


def main(update):
    """PATHS from the command line; then, with --update, update() and exit,
    else run the calling module's tests."""
    argv = sys.argv
    PATHS.cli, PATHS.src = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    PATHS.check = os.path.join(PATHS.src, "tools", "check_run.py")
    if "--update" in argv[3:]:
        update()
        sys.exit(0)
    if not os.path.exists(PATHS.check):
        sys.exit(f"{os.path.basename(argv[0])}: {PATHS.check} not found")
    unittest.main(argv=[argv[0], "-v"])
