#!/usr/bin/env python3
"""An installed or moved CLI finds its bundled scenarios, and a user's
folder given by FORMATION_SCENARIOS takes their place; no path of the
build machine is baked in.

usage: test_install.py FORMATION_CLI SOURCE_DIR BUILD_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

CLI = SRC = BUILD = None


def run(cli, *args, env=None, cwd="/"):
    full = dict(os.environ)
    full.pop("FORMATION_SCENARIOS", None)
    full.update(env or {})
    return subprocess.run([cli, *args], capture_output=True, text=True, timeout=300, cwd=cwd, env=full)


class Install(unittest.TestCase):
    def test_an_installed_cli_finds_its_scenarios_from_any_folder(self):
        with tempfile.TemporaryDirectory() as prefix:
            p = subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix], capture_output=True, text=True,
                               timeout=300)
            self.assertEqual(p.returncode, 0, p.stderr)
            cli = os.path.join(prefix, "bin", "formation")
            self.assertTrue(os.path.isfile(os.path.join(prefix, "share", "formation", "scenarios", "thesis",
                                                        "ch8-concave.yaml")))
            with tempfile.TemporaryDirectory() as elsewhere:
                p = run(cli, "list-scenarios", cwd=elsewhere)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn("thesis/ch8-concave", p.stdout)
                self.assertIn("hardware/x80-goal", p.stdout)
                p = run(cli, "validate", "thesis/ch8-concave", cwd=elsewhere)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn(os.path.join(prefix, "share", "formation", "scenarios"), p.stdout)

    def test_a_moved_source_tree_is_not_looked_for(self):
        # A copy of the CLI with no scenarios beside it lists none, whatever
        # the tree it was built in holds.
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "bin"))
            cli = os.path.join(d, "bin", "formation")
            shutil.copy(CLI, cli)
            p = run(cli, "list-scenarios", cwd=d)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertNotIn("thesis/ch8-concave", p.stdout)
            self.assertIn("no bundled scenarios", p.stderr)

    def test_formation_scenarios_names_the_folder(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "mine"))
            with open(os.path.join(d, "mine", "corridor.yaml"), "w") as f:
                f.write("description: my own corridor\ngoal: {position: [3, 0]}\nrobots:\n  - pose: [0, 0, 0]\n")
            p = run(CLI, "list-scenarios", env={"FORMATION_SCENARIOS": d})
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("mine/corridor", p.stdout)
            self.assertIn("my own corridor", p.stdout)
            self.assertNotIn("thesis/ch8-concave", p.stdout)
            self.assertEqual(run(CLI, "validate", "mine/corridor", env={"FORMATION_SCENARIOS": d}).returncode, 0)


if __name__ == "__main__":
    CLI, SRC, BUILD = (os.path.abspath(a) for a in sys.argv[1:4])
    unittest.main(argv=[sys.argv[0], "-v"])
