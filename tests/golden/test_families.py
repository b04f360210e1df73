#!/usr/bin/env python3
"""Golden runs of hard world-family instances: worlds of `formation new
--world FAMILY` where the thesis' navigator (or, for a formation, followers
without the leader's trail) does not get through in 600 s, and the default
navigator does (docs/robustness.md's studies); clutter-44 is one where the
default navigator itself stalled, wedged between two obstacles, until it
learned to mark a way it cannot pass as shut, and gap-platoon3-67 one where
the last follower stalled at a jamb's end on the leader's trail, and
gap-platoon5-123 one whose leader ends facing away from the wall 1.5 m
behind it, its file pointed into the wall until the slots at rest turned
away from what the leader sensed. Each is
generated afresh, must arrive (a formation: its whole team in) with no
contact and pass the independent re-check (tools/check_run.py), and must
run as recorded in tests/golden/expected_families.json (steps and final
state hash), so a change of the generators or the navigators that still
arrives is seen;
after a deliberate change, regenerate it with
    test_families.py FORMATION_CLI SOURCE_DIR --update

usage: test_families.py FORMATION_CLI SOURCE_DIR [--update]
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

from golden_main import PATHS, main, write_expected

EXPECTED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "expected_families.json")

# name: the arguments of `formation new` after --world.
INSTANCES = {
    "trap-123": ["trap", "--seed", "123"],
    "gap-98": ["gap", "--seed", "98"],
    "rooms-45": ["rooms", "--seed", "45"],
    "maze-45": ["maze", "--seed", "45"],
    "clutter-79": ["clutter", "--family", "--seed", "79"],
    "clutter-44": ["clutter", "--family", "--seed", "44"],
    "cave-39": ["cave", "--family", "--seed", "39"],
    "gap-v3-185": ["gap", "--seed", "185", "--team", "v", "--robots", "3", "--param", "width=1.0:3.0"],
    "gap-v5-105": ["gap", "--seed", "105", "--team", "v", "--robots", "5", "--param", "width=1.0:3.0"],
    "gap-platoon3-67": ["gap", "--seed", "67", "--team", "platoon", "--robots", "3", "--param", "width=1.0:3.0"],
    "gap-platoon3-142": ["gap", "--seed", "142", "--team", "platoon", "--robots", "3", "--param", "width=1.0:3.0"],
    "gap-platoon5-188": ["gap", "--seed", "188", "--team", "platoon", "--robots", "5", "--param", "width=1.0:3.0"],
    "gap-platoon5-123": ["gap", "--seed", "123", "--team", "platoon", "--robots", "5", "--param", "width=1.0:3.0"],
}


def cli(*args):
    proc = subprocess.run([PATHS.cli, *args], capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        raise AssertionError(f"formation {' '.join(args)} exited {proc.returncode}: {proc.stderr}")


def generate_and_run(name, d):
    scn = os.path.join(d, name + ".yaml")
    cli("new", "--world", *INSTANCES[name], "--out", scn, "--quiet")
    out = os.path.join(d, "run")
    cli("run", scn, "--out", out, "--quiet")
    with open(os.path.join(out, "metrics.json")) as f:
        return scn, out, json.load(f)


class FamilyInstances(unittest.TestCase):
    def test_hard_instances_arrive_cleanly_as_recorded(self):
        with open(EXPECTED) as f:
            expected = json.load(f)
        self.assertEqual(sorted(expected), sorted(INSTANCES), "expected_families.json lists other instances")
        for name in sorted(INSTANCES):
            with self.subTest(instance=name), tempfile.TemporaryDirectory() as d:
                scn, out, m = generate_and_run(name, d)
                if "formation" in m:
                    self.assertEqual(m["stop_reason"], "team_arrived", f"at t={m['sim_time']}")
                    self.assertTrue(m["formation"]["team_arrived"])
                else:
                    self.assertEqual(m["stop_reason"], "all_arrived", f"at t={m['sim_time']}")
                self.assertEqual(m["obstacle_collisions"], 0)
                self.assertEqual(m["robot_collisions"], 0)
                proc = subprocess.run([sys.executable, PATHS.check, scn, out], capture_output=True, text=True,
                                      cwd=PATHS.src, timeout=900)
                self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
                self.assertEqual({"steps": m["steps"], "state_hash": m["state_hash"]}, expected[name])


def update():
    out = {}
    for name in sorted(INSTANCES):
        with tempfile.TemporaryDirectory() as d:
            _, _, m = generate_and_run(name, d)
        out[name] = {"steps": m["steps"], "state_hash": m["state_hash"]}
    write_expected(EXPECTED, out)


if __name__ == "__main__":
    main(update)
