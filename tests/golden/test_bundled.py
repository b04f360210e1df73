#!/usr/bin/env python3
"""Golden scenario tests: every bundled scenario runs headless with the CLI,
reaches its goal with no collision, passes the independent re-check
(../shared/tools/check_run.py), and runs bit-identically twice; the APF
baseline stays trapped in the concave obstacle.

usage: test_bundled.py FORMATION_CLI SOURCE_DIR
"""
import glob
import json
import os
import subprocess
import sys
import tempfile
import unittest

CLI = SRC = CHECK = None


def run(scenario, out, *extra):
    proc = subprocess.run([CLI, "run", scenario, "--out", out, "--quiet", *extra],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise AssertionError(f"formation run {scenario} exited {proc.returncode}: {proc.stderr}")
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def check(scenario, out):
    proc = subprocess.run([sys.executable, CHECK, scenario, out], capture_output=True, text=True,
                          cwd=SRC, timeout=600)
    last = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else proc.stderr
    if proc.returncode != 0:
        raise AssertionError(f"check_run {os.path.basename(scenario)}: {last}")
    return last


class Bundled(unittest.TestCase):
    def scenarios(self):
        files = sorted(glob.glob(os.path.join(SRC, "scenarios", "**", "*.yaml"), recursive=True))
        self.assertGreaterEqual(len(files), 4)
        return files

    def test_every_bundled_scenario_arrives_cleanly_and_passes_check_run(self):
        for scn in self.scenarios():
            with self.subTest(scenario=os.path.relpath(scn, SRC)), tempfile.TemporaryDirectory() as out:
                m = run(scn, out)
                self.assertTrue(m["all_arrived"], f"stop_reason {m['stop_reason']} at t={m['sim_time']}")
                self.assertEqual(m["obstacle_collisions"], 0)
                self.assertEqual(m["robot_collisions"], 0)
                self.assertTrue(os.path.getsize(os.path.join(out, "final.png")) > 1000)
                check(scn, out)

    def test_runs_are_bit_identical(self):
        for scn in self.scenarios():
            with self.subTest(scenario=os.path.relpath(scn, SRC)), tempfile.TemporaryDirectory() as a, \
                    tempfile.TemporaryDirectory() as b:
                ma, mb = run(scn, a), run(scn, b)
                self.assertEqual(ma["state_hash"], mb["state_hash"])
                with open(os.path.join(a, "trajectory.csv"), "rb") as fa, \
                        open(os.path.join(b, "trajectory.csv"), "rb") as fb:
                    self.assertEqual(fa.read(), fb.read())

    def test_apf_stays_trapped_in_the_concave_obstacle(self):
        scn = os.path.join(SRC, "scenarios", "thesis", "ch8-concave.yaml")
        with tempfile.TemporaryDirectory() as out:
            m = run(scn, out, "--set", "controller.type=apf")
            self.assertEqual(m["controller"], "apf")
            self.assertFalse(m["all_arrived"])
            self.assertEqual(m["stop_reason"], "max_time")
            self.assertEqual(m["obstacle_collisions"], 0)
            x, y, _ = m["robots"][0]["final_pose"]
            # Inside the C: between its open end (x 2.2) and its back wall (x 3.8).
            self.assertTrue(2.2 < x < 3.8 and abs(y) < 0.9, f"final position ({x:.2f}, {y:.2f})")
            check(scn, out)

    def test_a_thinned_trajectory_still_passes_check_run(self):
        scn = os.path.join(SRC, "scenarios", "thesis", "ch8-one-obstacle.yaml")
        with tempfile.TemporaryDirectory() as out:
            run(scn, out, "--record-every", "5")
            with open(os.path.join(out, "trajectory.csv")) as f:
                rows = f.read().splitlines()
            self.assertEqual(rows[0], "t,robot,x,y,theta,v,omega")
            self.assertEqual(rows[1].split(",")[0], "0")
            self.assertEqual(rows[2].split(",")[0], "0.5")
            check(scn, out)


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    CHECK = os.path.join(os.path.dirname(SRC), "shared", "tools", "check_run.py")
    if not os.path.exists(CHECK):
        sys.exit(f"test_bundled: {CHECK} not found (shared/ must sit beside the project)")
    unittest.main(argv=[sys.argv[0], "-v"])
