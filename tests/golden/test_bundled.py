#!/usr/bin/env python3
"""Golden scenario tests: every bundled scenario runs headless with the CLI,
reaches its goal with no collision, passes the independent re-check
(tools/check_run.py), and runs bit-identically twice; the APF
baseline stays trapped in the concave obstacle.

Each run's step count and final state hash are also compared with
tests/golden/expected.json, so a change of behaviour that still arrives is
seen; after a deliberate change, regenerate it with
    test_bundled.py FORMATION_CLI SOURCE_DIR --update

usage: test_bundled.py FORMATION_CLI SOURCE_DIR [--update]
"""
import glob
import json
import os
import subprocess
import sys
import tempfile
import unittest

from golden_main import PATHS, main, write_expected

import yaml

EXPECTED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "expected.json")
# Runs of the thesis' navigator (controller.params.variant: thesis) as they
# were before the memory variant became the default; kept by hand.
EXPECTED_THESIS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "expected_thesis.json")


def run(scenario, out, *extra):
    proc = subprocess.run([PATHS.cli, "run", scenario, "--out", out, "--quiet", *extra],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise AssertionError(f"formation run {scenario} exited {proc.returncode}: {proc.stderr}")
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def trajectory_lines(out):
    """trajectory.csv's lines, as bytes."""
    with open(os.path.join(out, "trajectory.csv"), "rb") as f:
        return f.read().splitlines()


def stop_of(scenario):
    with open(scenario) as f:
        return (yaml.safe_load(f).get("sim") or {}).get("stop", "all_arrived")


def check(scenario, out):
    proc = subprocess.run([sys.executable, PATHS.check, scenario, out], capture_output=True, text=True,
                          cwd=PATHS.src, timeout=600)
    last = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else proc.stderr
    if proc.returncode != 0:
        raise AssertionError(f"check_run {os.path.basename(scenario)}: {last}")
    return last


class Bundled(unittest.TestCase):
    def scenarios(self):
        files = sorted(glob.glob(os.path.join(PATHS.src, "scenarios", "**", "*.yaml"), recursive=True))
        self.assertGreaterEqual(len(files), 4)
        return files

    def test_every_bundled_scenario_arrives_cleanly_and_passes_check_run(self):
        for scn in self.scenarios():
            with self.subTest(scenario=os.path.relpath(scn, PATHS.src)), tempfile.TemporaryDirectory() as out:
                m = run(scn, out)
                if "formation" in m:
                    # A formation's run ends when its leader arrives.
                    self.assertEqual(m["stop_reason"], "leader_arrived", f"at t={m['sim_time']}")
                    leader = m["robots"][m["formation"]["leader"]]
                    self.assertTrue(leader["arrived"])
                elif stop_of(scn) == "first_arrived":
                    # The thesis' swarm runs end at their first arrival.
                    self.assertEqual(m["stop_reason"], "first_arrived", f"at t={m['sim_time']}")
                    self.assertGreaterEqual(m["arrived_count"], 1)
                else:
                    self.assertTrue(m["all_arrived"], f"stop_reason {m['stop_reason']} at t={m['sim_time']}")
                self.assertEqual(m["obstacle_collisions"], 0)
                self.assertEqual(m["robot_collisions"], 0)
                self.assertTrue(os.path.getsize(os.path.join(out, "final.png")) > 1000)
                check(scn, out)

    def test_runs_match_the_recorded_golden_results(self):
        with open(EXPECTED) as f:
            expected = json.load(f)
        names = [os.path.relpath(s, PATHS.src) for s in self.scenarios()]
        self.assertEqual(sorted(expected), sorted(names), "expected.json lists other scenarios (run --update)")
        for scn, name in zip(self.scenarios(), names):
            with self.subTest(scenario=name), tempfile.TemporaryDirectory() as out:
                m = run(scn, out)
                self.assertEqual({"steps": m["steps"], "state_hash": m["state_hash"]}, expected[name])

    def test_the_thesis_variant_runs_as_the_navigator_did_before_it_had_memory(self):
        with open(EXPECTED_THESIS) as f:
            expected = json.load(f)
        for name, want in sorted(expected.items()):
            with self.subTest(scenario=name), tempfile.TemporaryDirectory() as out:
                m = run(os.path.join(PATHS.src, name), out, "--set", "controller.params.variant=thesis")
                self.assertEqual({"steps": m["steps"], "state_hash": m["state_hash"]}, want)

    def test_formations_in_open_terrain_settle_in_their_slots(self):
        open_terrain = [s for s in self.scenarios() if os.path.basename(s).startswith("ch9-")
                        and "obstacles" not in open(s).read()]
        self.assertGreaterEqual(len(open_terrain), 6)
        for scn in open_terrain:
            with self.subTest(scenario=os.path.relpath(scn, PATHS.src)), tempfile.TemporaryDirectory() as out:
                f = run(scn, out)["formation"]
                self.assertGreater(f["error_samples"], 0)
                self.assertLess(f["rms_error"], 0.15)
                self.assertLess(f["final_error"], 0.15)

    def test_passages_reshape_the_v_as_the_thesis_describes(self):
        def events(name):
            with tempfile.TemporaryDirectory() as out:
                return run(os.path.join(PATHS.src, "scenarios", "thesis", name + ".yaml"), out)["formation"]["reconfigurations"]
        self.assertEqual(events("ch9-v-wide-passage"), [])
        for name in ("ch9-v-narrow-passage", "ch9-x80-v-narrow-passage"):
            with self.subTest(scenario=name):
                ev = events(name)
                self.assertEqual(ev[0]["to"], "v")
                self.assertLess(ev[0]["to_angle_deg"], 29.0)
                self.assertIn("passage", ev[0]["why"])
                self.assertNotIn("platoon", [e["to"] for e in ev])
                self.assertEqual((ev[-1]["to"], round(ev[-1]["to_angle_deg"])), ("v", 30))
        for name in ("ch9-v-very-narrow-passage", "ch9-x80-v-very-narrow-passage"):
            with self.subTest(scenario=name):
                ev = events(name)
                self.assertIn("platoon", [e["to"] for e in ev])
                self.assertEqual((ev[-1]["to"], round(ev[-1]["to_angle_deg"])), ("v", 30))

    def test_runs_are_bit_identical(self):
        for scn in self.scenarios():
            with self.subTest(scenario=os.path.relpath(scn, PATHS.src)), tempfile.TemporaryDirectory() as a, \
                    tempfile.TemporaryDirectory() as b:
                ma, mb = run(scn, a), run(scn, b)
                self.assertEqual(ma["state_hash"], mb["state_hash"])
                # Byte for byte, the header first (each run's own id is in metrics.json).
                ta, tb = trajectory_lines(a), trajectory_lines(b)
                self.assertEqual(ta[0], b"t,robot,x,y,theta,v,omega")
                self.assertEqual(ta, tb)
                self.assertNotEqual(ma["run_id"], mb["run_id"])
                self.assertEqual(ma["trajectory_crc32"], mb["trajectory_crc32"])

    def test_apf_stays_trapped_in_the_concave_obstacle(self):
        scn = os.path.join(PATHS.src, "scenarios", "thesis", "ch8-concave.yaml")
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

    def test_a_thinned_trajectory_keeps_exactly_every_kth_step(self):
        # check_run tests each step's motion only where rows are one step
        # apart, so a thinned file is also compared with the full one.
        scn = os.path.join(PATHS.src, "scenarios", "thesis", "ch8-one-obstacle.yaml")
        with tempfile.TemporaryDirectory() as full, tempfile.TemporaryDirectory() as thin:
            m = run(scn, full)
            run(scn, thin, "--record-every", "7")
            rows, kept = trajectory_lines(full), trajectory_lines(thin)  # the header first
            steps = m["steps"]
            want = [rows[0]] + [rows[1 + k] for k in range(steps) if k % 7 == 0] + [rows[1 + steps]]
            self.assertEqual(kept, want)
            check(scn, thin)

def update():
    out = {}
    for scn in sorted(glob.glob(os.path.join(PATHS.src, "scenarios", "**", "*.yaml"), recursive=True)):
        with tempfile.TemporaryDirectory() as d:
            m = run(scn, d)
        out[os.path.relpath(scn, PATHS.src)] = {"steps": m["steps"], "state_hash": m["state_hash"]}
    write_expected(EXPECTED, out)


if __name__ == "__main__":
    main(update)
