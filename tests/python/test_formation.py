#!/usr/bin/env python3
"""The Python module: scenarios load from names, files and dicts with the
CLI's overrides and errors; a simulation stepped from Python is the one the
CLI runs (the golden hashes); poses, twists and readings are views that
follow the simulation; controllers written in Python drive the robots they
are given, deterministically, and their faults are reported, not hidden;
runs write what `formation run` writes; runs on Python threads proceed side
by side with the results of serial ones.

usage: test_formation.py SOURCE_DIR  (with the package on PYTHONPATH)
"""
import concurrent.futures
import gc
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import weakref

import numpy as np

import formation

SRC = None


def golden(name):
    with open(os.path.join(SRC, "tests", "golden", "expected.json")) as f:
        return json.load(f)[f"scenarios/{name}.yaml"]


class GoStraight:
    """Heads for the goal, slowing where the sonars see something near."""

    def __init__(self):
        self.seen = []

    def decide(self, obs):
        self.seen.append(obs.ranges.copy())
        if obs.goal is None:
            return (0.0, 0.0)
        x, y, theta = obs.pose
        gx, gy = obs.goal
        error = math.atan2(gy - y, gx - x) - theta
        error = math.atan2(math.sin(error), math.cos(error))
        ahead = min([r.range for r in obs.sensors if r.hit and abs(r.bearing) < 0.8] + [1.0])
        return (0.3 * max(0.0, math.cos(error)) * min(1.0, ahead), 1.2 * error)


class Scenarios(unittest.TestCase):
    def test_a_bundled_name_loads(self):
        scn = formation.load("thesis/ch8-concave")
        self.assertEqual(scn.name, "thesis/ch8-concave")
        self.assertEqual(scn.controller, "velocity_potential")
        self.assertEqual(scn.robot_names, ["x80"])
        self.assertIn("thesis/ch8-concave", [name for name, _ in formation.bundled()])

    def test_overrides_as_a_dict_or_as_the_cli_writes_them(self):
        a = formation.load("thesis/ch8-concave", set={"sim.max_time": 12.5, "controller.type": "apf"})
        b = formation.load("thesis/ch8-concave", set=["sim.max_time=12.5", "controller.type=apf"])
        for s in (a, b):
            self.assertEqual(s.max_time, 12.5)
            self.assertEqual(s.controller, "apf")

    def test_a_dict_is_a_scenario(self):
        scn = formation.load({"name": "corridor", "goal": {"position": [3, 0]},
                              "robots": [{"name": "a", "pose": [0, 0, 0]}]})
        self.assertEqual(scn.robot_names, ["a"])
        r = formation.run(scn)
        self.assertEqual(r["stop_reason"], "all_arrived")

    def test_errors_name_the_key(self):
        with self.assertRaises(formation.ScenarioError) as e:
            formation.load("thesis/ch8-concave", set={"sim.dtt": 0.1})
        self.assertIn("dtt", str(e.exception))
        with self.assertRaises(formation.ScenarioError) as e:
            formation.load({"robots": [{"pose": [0, 0, "east"]}]})
        self.assertIn("<dict>", str(e.exception))
        self.assertTrue(issubclass(formation.ScenarioError, ValueError))
        with self.assertRaises(ValueError):
            formation.load("no/such/scenario")
        with self.assertRaises(ValueError):
            formation.load("thesis/ch8-concave", set=["no equals sign"])
        with self.assertRaises(TypeError):
            formation.load("thesis/ch8-concave", set="seed=7")
        with self.assertRaises(TypeError):
            formation.Simulation(None)
        with self.assertRaises(TypeError):
            formation.run(None)


class Stepping(unittest.TestCase):
    def test_stepping_from_python_is_the_cli_run(self):
        for name in ("thesis/ch8-concave", "thesis/ch9-v-narrow-passage", "thesis/ch10-swarm-12"):
            with self.subTest(name):
                sim = formation.Simulation(formation.load(name))
                while not sim.done:
                    sim.step(37)
                m = sim.metrics()
                self.assertEqual(m["state_hash"], golden(name)["state_hash"])
                self.assertEqual(m["steps"], golden(name)["steps"])
                self.assertEqual(sim.tick, golden(name)["steps"])

    def test_threads_change_nothing(self):
        scn = formation.load("thesis/ch10-swarm-12", set={"sim.max_time": 20})
        hashes = set()
        for threads in (1, 2):
            sim = formation.Simulation(scn, threads=threads)
            sim.step(10**6)
            self.assertEqual(sim.threads, threads)
            hashes.add(sim.state_hash)
        self.assertEqual(len(hashes), 1)

    def test_poses_twists_and_readings_are_views_of_the_simulation(self):
        sim = formation.Simulation(formation.load("thesis/ch10-swarm-12"))
        poses, twists, ranges, hits = sim.poses, sim.twists, sim.ranges, sim.hits
        self.assertEqual(poses.shape, (12, 3))
        self.assertEqual(twists.shape, (12, 2))
        self.assertEqual(ranges.shape, (12, 13))
        self.assertEqual(hits.dtype, np.bool_)
        before = poses.copy()
        sim.step(5)
        # The same memory, now showing the fifth step.
        self.assertFalse(np.array_equal(before, poses))
        self.assertTrue(np.shares_memory(poses, sim.poses))
        self.assertTrue(np.array_equal(poses, sim.poses))
        self.assertTrue(np.all(twists[:, 0] > 0.0))
        with self.assertRaises(ValueError):
            poses[0, 0] = 1.0
        # The metrics' final poses are these.
        final = np.array([r["final_pose"] for r in sim.metrics()["robots"]])
        self.assertTrue(np.array_equal(final, poses))
        # A view keeps its simulation alive: it outlives the name it was read from.
        self.assertIs(poses.base, sim)
        alive = weakref.ref(sim)
        del sim
        gc.collect()
        self.assertIsNotNone(alive())
        self.assertTrue(np.all(np.isfinite(poses)))
        del poses, twists, ranges, hits, before
        gc.collect()
        self.assertIsNone(alive())

    def test_the_readings_are_those_the_controllers_got(self):
        ctl = GoStraight()
        sim = formation.Simulation(formation.load("thesis/ch8-concave"), controllers={"x80": ctl})
        for _ in range(40):
            sim.step()
            np.testing.assert_array_equal(ctl.seen[-1], sim.ranges[0])
        self.assertTrue(np.any(sim.hits[0]))


class PythonControllers(unittest.TestCase):
    def test_a_python_controller_drives_its_robot_and_no_other(self):
        scn = formation.load("thesis/ch10-swarm-12", set={"sim.max_time": 15})

        class Still:
            calls = 0

            def decide(self, obs):
                Still.calls += 1
                self.last = obs
                return formation_command(0.0, 0.0)

        still = Still()
        sim = formation.Simulation(scn, controllers={3: still})
        start = sim.poses.copy()
        sim.step(100)
        self.assertEqual(Still.calls, 100)
        np.testing.assert_array_equal(sim.poses[3], start[3])
        self.assertGreater(np.linalg.norm(sim.poses[0, :2] - start[0, :2]), 0.3)
        self.assertEqual(still.last.robot, sim.names[3])
        self.assertAlmostEqual(still.last.time, 9.9)
        self.assertEqual(len(still.last.sensors), 13)
        self.assertEqual(still.last.ranges.shape, (13,))
        # The simulation runs on one thread when Python decides.
        self.assertEqual(sim.threads, 1)
        with self.assertRaises(ValueError):
            formation.Simulation(scn, controllers={3: Still()}, threads=2)

    def test_a_python_controller_arrives_deterministically(self):
        scn = formation.load("thesis/ch8-concave", set={"controller.type": "apf"})
        runs = [formation.run(scn, controllers={"x80": GoStraight()})["metrics"] for _ in range(2)]
        self.assertEqual(runs[0]["state_hash"], runs[1]["state_hash"])
        self.assertEqual(runs[0]["controller"], "python")
        self.assertGreater(runs[0]["robots"][0]["path_length"], 1.0)

    def test_a_follower_is_told_its_place(self):
        seen = []

        class Follow:
            def decide(self, obs):
                seen.append(obs.formation)
                return (0.0, 0.0)

        scn = formation.load("thesis/ch9-v-narrow-passage")
        sim = formation.Simulation(scn, controllers={1: Follow()})
        sim.step(30)
        self.assertIsNotNone(seen[-1])
        self.assertGreater(seen[-1].rho_d, 0.0)
        self.assertEqual(seen[-1].trail.shape[1], 2)
        self.assertEqual(len(seen[-1].reference_pose), 3)

    def test_what_a_controller_raises_reaches_the_caller(self):
        class Broken:
            def decide(self, obs):
                if obs.time > 0.5:
                    raise ZeroDivisionError("deliberately")
                return (0.1, 0.0)

        sim = formation.Simulation(formation.load("thesis/ch8-concave"), controllers={"x80": Broken()})
        with self.assertRaises(ZeroDivisionError):
            sim.step(100)
        # A half-taken step is not built on.
        with self.assertRaises(RuntimeError):
            sim.step()

    def test_a_command_that_is_not_two_finite_numbers_is_refused(self):
        for bad in [(math.nan, 0.0), (0.1, math.inf), "go", (1.0, 2.0, 3.0), None, 0.3, True, (True, 0.0)]:
            with self.subTest(bad=bad):
                class Bad:
                    def decide(self, obs, bad=bad):
                        return bad

                sim = formation.Simulation(formation.load("thesis/ch8-concave"), controllers={"x80": Bad()})
                with self.assertRaises(ValueError) as e:
                    sim.step()
                self.assertIn("robot 'x80'", str(e.exception))

    def test_a_controller_without_decide_or_an_unknown_robot_is_refused(self):
        scn = formation.load("thesis/ch8-concave")
        with self.assertRaises(TypeError):
            formation.Simulation(scn, controllers={"x80": object()})
        with self.assertRaises(KeyError):
            formation.Simulation(scn, controllers={"nobody": GoStraight()})
        with self.assertRaises(KeyError):
            formation.Simulation(scn, controllers={5: GoStraight()})
        with self.assertRaises(TypeError):
            formation.Simulation(scn, controllers={True: GoStraight()})
        with self.assertRaises(ValueError):
            formation.Simulation(scn, controllers={0: GoStraight(), "x80": GoStraight()})


def interrupted(test, script, ready, after_s, timeout_s=120):
    """Runs `script` in a new interpreter, sends it SIGINT `after_s`
    seconds after it printed `ready`, and returns (returncode, stdout, stderr)."""
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    test.assertEqual(p.stdout.readline().strip(), ready)
    time.sleep(after_s)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=timeout_s)
    return p.returncode, out, err


def assert_interrupted_run(test, returncode, err, out_dir):
    """The run ended on KeyboardInterrupt with its files whole; returns its metrics."""
    test.assertNotEqual(returncode, 0)
    test.assertIn("KeyboardInterrupt", err)
    with open(os.path.join(out_dir, "metrics.json")) as f:
        m = json.load(f)
    test.assertTrue(m["complete"])
    test.assertEqual(m["stop_reason"], "interrupted")
    test.assertGreater(m["steps"], 0)
    return m


def formation_command(v, omega):
    class Command:
        pass

    c = Command()
    c.v, c.omega = v, omega
    return c


class Runs(unittest.TestCase):
    def test_a_run_writes_its_directory(self):
        with tempfile.TemporaryDirectory() as d:
            r = formation.run(formation.load("thesis/ch8-concave"), out=d)
            self.assertEqual(r["end"], "done")
            with open(os.path.join(d, "metrics.json")) as f:
                written = json.load(f)
            self.assertTrue(written["complete"])
            self.assertEqual(written["state_hash"], golden("thesis/ch8-concave")["state_hash"])
            self.assertEqual(written["state_hash"], r["metrics"]["state_hash"])
            for f in ("scenario.yaml", "trajectory.csv", "final.png"):
                self.assertTrue(os.path.isfile(os.path.join(d, f)), f)

    def test_a_simulation_runs_once_and_from_its_start(self):
        sim = formation.Simulation(formation.load("thesis/ch8-concave"))
        sim.step()
        with self.assertRaises(RuntimeError):
            sim.run()

    def test_runs_on_python_threads_are_the_serial_runs(self):
        scenarios = [formation.load("thesis/ch10-swarm-12", set={"seed": s, "sim.max_time": 30}) for s in (1, 2, 3, 4)]
        serial = [formation.run(s, pictures=False)["metrics"]["state_hash"] for s in scenarios]
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            threaded = list(pool.map(lambda s: formation.run(s, pictures=False)["metrics"]["state_hash"], scenarios))
        self.assertEqual(serial, threaded)

    def test_ctrl_c_ends_a_run_with_its_files_written(self):
        with tempfile.TemporaryDirectory() as d:
            script = ("import formation, sys\n"
                      "scn = formation.load('thesis/ch10-circle-swap-100', set={'sim.max_time': 100000, 'sim.stop': 'max_time'})\n"
                      "print('running', flush=True)\n"
                      f"formation.run(scn, out={d!r}, pictures=False)\n")
            rc, _, err = interrupted(self, script, "running", 2.0)
            assert_interrupted_run(self, rc, err, d)

    def test_ctrl_c_ends_a_run_of_python_controllers_with_its_files_written(self):
        # Python takes the Ctrl-C inside a decide: the run still ends whole.
        with tempfile.TemporaryDirectory() as d:
            script = ("import formation, time\n"
                      "class Slow:\n"
                      "    def decide(self, obs):\n"
                      "        time.sleep(0.001)\n"
                      "        return (0.1, 0.2)\n"
                      "scn = formation.load('thesis/ch10-swarm-12', set={'sim.max_time': 100000, "
                      "'sim.stop': 'max_time'})\n"
                      "print('running', flush=True)\n"
                      f"formation.run(scn, out={d!r}, pictures=False, controllers={{i: Slow() for i in range(12)}})\n")
            rc, _, err = interrupted(self, script, "running", 2.0)
            m = assert_interrupted_run(self, rc, err, d)
            self.assertEqual(m["controller"], "python")

    def test_a_run_lets_other_python_threads_run(self):
        # The GIL is released while a run steps: a counting thread counts on.
        scn = formation.load("thesis/ch10-circle-swap-100", set={"sim.max_time": 60, "sim.stop": "max_time"})
        counted, running = [0], threading.Event()

        def count():
            running.set()
            while running.is_set():
                counted[0] += 1

        t = threading.Thread(target=count)
        t.start()
        running.wait()
        start = counted[0]
        formation.run(scn, pictures=False)
        during = counted[0] - start
        running.clear()
        t.join()
        self.assertGreater(during, 10000)

    def test_ctrl_c_stops_stepping_between_steps(self):
        script = ("import formation\n"
                  "scn = formation.load('thesis/ch10-circle-swap-100', set={'sim.max_time': 100000, "
                  "'sim.stop': 'max_time'})\n"
                  "sim = formation.Simulation(scn)\n"
                  "print('stepping', flush=True)\n"
                  "try:\n"
                  "    sim.step(10**9)\n"
                  "except KeyboardInterrupt:\n"
                  "    tick = sim.tick\n"
                  "    sim.step()\n"
                  "    print('stopped', tick > 0, sim.tick == tick + 1, sim.done, flush=True)\n")
        rc, out, err = interrupted(self, script, "stepping", 1.0)
        self.assertEqual(rc, 0, err)
        self.assertEqual(out.strip(), "stopped True True False")

    def test_a_simulation_stepped_by_another_thread_is_refused(self):
        started, release = threading.Event(), threading.Event()

        class Holds:
            def decide(self, obs):
                started.set()
                if release.is_set():
                    raise RuntimeError("released")
                return (0.0, 0.0)

        scn = formation.load("thesis/ch10-swarm-12", set={"sim.max_time": 100000, "sim.stop": "max_time"})
        sim = formation.Simulation(scn, controllers={0: Holds()})
        errors = []

        def stepping():
            try:
                sim.step(10**9)
            except RuntimeError as e:
                errors.append(str(e))

        t = threading.Thread(target=stepping)
        t.start()
        self.assertTrue(started.wait(60))
        with self.assertRaisesRegex(RuntimeError, "another thread"):
            sim.step()
        with self.assertRaisesRegex(RuntimeError, "another thread"):
            sim.interrupt()
        for read in (lambda: sim.metrics(), lambda: sim.stop_reason, lambda: sim.tick, lambda: sim.poses):
            with self.assertRaisesRegex(RuntimeError, "another thread"):
                read()
        release.set()
        t.join(60)
        self.assertEqual(errors, ["released"])

    def test_a_sweep_runs_its_study(self):
        with tempfile.TemporaryDirectory() as d:
            spec = os.path.join(d, "study.yaml")
            with open(spec, "w") as f:
                f.write("name: tiny\nworlds:\n  - family: gap\nseeds: {from: 1, count: 3}\n"
                        "controllers:\n  - {name: memory}\n")
            r = formation.sweep(spec, os.path.join(d, "out"), jobs=2)
            self.assertEqual(r["total"], 3)
            self.assertEqual(r["ran"], 3)
            with open(os.path.join(d, "out", "runs.csv")) as f:
                self.assertEqual(len(f.read().strip().splitlines()), 4)
            # Run again: everything is found finished.
            self.assertEqual(formation.sweep(spec, os.path.join(d, "out"))["resumed"], 3)

    def test_ctrl_c_stops_a_sweep_and_a_later_one_resumes(self):
        with tempfile.TemporaryDirectory() as d:
            spec, out = os.path.join(d, "study.yaml"), os.path.join(d, "out")
            with open(spec, "w") as f:
                f.write("name: long\nworlds:\n  - family: cave\nseeds: {from: 1, count: 400}\n"
                        "controllers:\n  - {name: memory}\n")
            script = ("import formation, sys\n"
                      "print('sweeping', flush=True)\n"
                      f"formation.sweep({spec!r}, {out!r}, jobs=1)\n")
            rc, _, err = interrupted(self, script, "sweeping", 3.0, timeout_s=300)
            self.assertNotEqual(rc, 0)
            self.assertIn("KeyboardInterrupt", err)
            with open(os.path.join(out, "runs.jsonl")) as f:
                finished = len(f.read().splitlines())
            self.assertGreater(finished, 0)
            self.assertLess(finished, 400)
            # The rest, with what was finished found there.
            r = formation.sweep(spec, out, jobs=2)
            self.assertEqual(r["resumed"], finished)
            self.assertEqual(r["resumed"] + r["ran"], 400)


if __name__ == "__main__":
    SRC = os.path.abspath(sys.argv[1])
    unittest.main(argv=[sys.argv[0], "-v"])
