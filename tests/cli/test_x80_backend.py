#!/usr/bin/env python3
"""`formation run --backend x80` against `formation x80-emulator` on
loopback: a scenario reaches its goal in real time, also over a link that
loses 10 % of its datagrams; a formation of three emulated X80s runs; a
controller killed outright leaves every robot stopped within one watchdog
period; Ctrl-C, SIGHUP and SIGQUIT stop them at once, a second Ctrl-C
forces the exit; no robot's first step is longer than dt; a robot that falls silent, a replaying link and a robot
that does not hear the stop end the run with exit 3; bad mappings and
paths that are not serial devices are refused. Every run passes
tools/check_run.py.

usage: test_x80_backend.py FORMATION_BINARY SOURCE_DIR
"""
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from udp_proxy import UdpProxy  # noqa: E402
from x80_emulator_process import EmulatorProcess  # noqa: E402

BINARY = None
SOURCE = None
# How far a wheel moves per encoder tick (an X80's 0.17 m wheel, 800 ticks a turn) [m].
METRES_PER_TICK = math.pi * 0.17 / 800


def scenario(name):
    return os.path.join(SOURCE, "scenarios", "hardware", name)


def Emulator(scn, *args, report_every=None):
    return EmulatorProcess(BINARY, "--scenario", scn, *args, report_every=report_every)


def metrics(out):
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def check(scn, out):
    r = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "check_run.py"), scn, out],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


class BackendTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def run_backend(self, scn, emu, *extra, timeout=120):
        out = os.path.join(self.tmp.name, "run")
        r = subprocess.run([BINARY, "run", scn, "--backend", "x80", *emu.robot_args(), "--out", out, "--quiet", *extra],
                           capture_output=True, text=True, timeout=timeout)
        return r, out

    def reaches_goal(self, *faults):
        scn = scenario("x80-goal.yaml")
        emu = Emulator(scn, *faults)
        try:
            r, out = self.run_backend(scn, emu)
        finally:
            code, stats, _, err = emu.finish()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(code, 0, err)
        m = metrics(out)
        self.assertEqual(m["stop_reason"], "all_arrived")
        self.assertEqual(m["obstacle_collisions"], 0)
        rc, text = check(scn, out)
        self.assertEqual(rc, 0, text)
        # Where the emulator put the robot is where odometry said it was.
        with open(os.path.join(out, "trajectory.csv")) as f:
            last = f.read().strip().splitlines()[-1].split(",")
        self.assertAlmostEqual(float(last[2]), stats["solo"]["x"], delta=0.02)
        self.assertEqual(stats["solo"]["wheels"], (0.0, 0.0), "stopped at the end")
        return m

    def test_reaches_its_goal_through_the_emulator(self):
        m = self.reaches_goal()
        self.assertLess(abs(m["robots"][0]["arrival_time"] - m["wall_time"]), 2.0, "in real time")

    def test_reaches_its_goal_with_ten_percent_packet_loss(self):
        self.reaches_goal("--loss", "0.1", "--fault-seed", "5")

    def test_a_platoon_of_three_emulated_x80s(self):
        scn = scenario("x80-platoon.yaml")
        emu = Emulator(scn)
        try:
            r, out = self.run_backend(scn, emu)
        finally:
            code, stats, _, err = emu.finish()
        self.assertEqual(r.returncode, 0, r.stderr)
        m = metrics(out)
        self.assertEqual(m["stop_reason"], "leader_arrived")
        self.assertEqual(m["robot_collisions"], 0)
        # Provenance: the backend and where each robot was reached.
        self.assertEqual(m["backend"], "x80")
        self.assertEqual([r["address"] for r in m["robots"]], [emu.addresses[r["name"]] for r in m["robots"]])
        self.assertEqual(m["addresses"], [r["address"] for r in m["robots"]])
        rc, text = check(scn, out)
        self.assertEqual(rc, 0, text)
        self.assertEqual(len(stats), 3)
        for name, s in stats.items():
            self.assertEqual(s["wheels"], (0.0, 0.0), name)
            self.assertGreater(s["x"], -1.9, f"{name} moved up behind the leader")
        # The first step lasts no longer than dt: no robot moves farther in it
        # than its command limit allows, but for the encoders' resolution.
        with open(os.path.join(out, "trajectory.csv")) as f:
            rows = [line.split(",") for line in f.read().strip().splitlines()[1:]]
        dt = m["dt"]
        for rb in m["robots"]:
            mine = [row for row in rows if int(row[1]) == rb["id"]]
            step = math.hypot(float(mine[1][2]) - float(mine[0][2]), float(mine[1][3]) - float(mine[0][3]))
            self.assertLessEqual(step, rb["v_max"] * dt + 3 * METRES_PER_TICK, rb["name"])

    def test_killing_the_controller_leaves_every_robot_stopped_within_a_watchdog_period(self):
        scn = scenario("x80-platoon.yaml")
        emu = Emulator(scn, "--watchdog", "0.5")
        try:
            run = subprocess.Popen([BINARY, "run", scn, "--backend", "x80", *emu.robot_args(), "--out",
                                    os.path.join(self.tmp.name, "killed"), "--quiet"])
            time.sleep(2.5)
            self.assertIsNone(run.poll(), "still running when killed")
            run.kill()
            run.wait()
            time.sleep(0.5 + 0.2)
        finally:
            code, stats, _, err = emu.finish()
        self.assertEqual(code, 0, err)
        for name, s in stats.items():
            self.assertEqual(s["wheels"], (0.0, 0.0), name)
            self.assertEqual(s["watchdog"], 1, f"{name}: stopped by its watchdog")

    def test_ctrl_c_stops_every_robot_at_once(self):
        scn = scenario("x80-platoon.yaml")
        emu = Emulator(scn, "--watchdog", "2")
        out = os.path.join(self.tmp.name, "interrupted")
        try:
            run = subprocess.Popen([BINARY, "run", scn, "--backend", "x80", *emu.robot_args(), "--out", out, "--quiet"],
                                   stderr=subprocess.PIPE, text=True)
            time.sleep(2.5)
            run.send_signal(signal.SIGINT)
            _, err_run = run.communicate(timeout=10)
        finally:
            code, stats, _, err = emu.finish()
        self.assertEqual(run.returncode, 130, err_run)
        self.assertIn("interrupted", err_run)
        for name, s in stats.items():
            self.assertEqual(s["wheels"], (0.0, 0.0), name)
            self.assertEqual(s["watchdog"], 0, f"{name}: stopped by the driver, not the watchdog")
        m = metrics(out)
        self.assertEqual(m["stop_reason"], "interrupted")
        rc, text = check(scn, out)
        self.assertEqual(rc, 0, text)

    def test_a_robot_that_falls_silent_ends_the_run(self):
        scn = scenario("x80-goal.yaml")
        emu = Emulator(scn)
        out = os.path.join(self.tmp.name, "lost")
        run = subprocess.Popen([BINARY, "run", scn, "--backend", "x80", *emu.robot_args(), "--out", out, "--quiet",
                                "--link-timeout", "0.3"], stderr=subprocess.PIPE, text=True)
        time.sleep(2.0)
        emu.proc.send_signal(signal.SIGSTOP)  # the robot goes dark
        try:
            _, err_run = run.communicate(timeout=20)
        finally:
            emu.proc.send_signal(signal.SIGCONT)
            emu.finish()
        self.assertEqual(run.returncode, 3, err_run)
        self.assertIn("no feedback", err_run)
        m = metrics(out)
        self.assertEqual(m["stop_reason"], "link_lost")

    def test_sighup_and_sigquit_stop_every_robot_and_write_complete_outputs(self):
        scn = scenario("x80-platoon.yaml")
        for sig in (signal.SIGHUP, signal.SIGQUIT):
            emu = Emulator(scn, "--watchdog", "5")
            out = os.path.join(self.tmp.name, f"signal{int(sig)}")
            try:
                run = subprocess.Popen([BINARY, "run", scn, "--backend", "x80", *emu.robot_args(), "--out", out,
                                        "--quiet"], stderr=subprocess.PIPE, text=True)
                time.sleep(2.5)
                run.send_signal(sig)  # the terminal closed, or Ctrl-backslash
                _, err_run = run.communicate(timeout=15)
            finally:
                code, stats, _, err = emu.finish()
            self.assertEqual(run.returncode, 130, (sig, err_run))
            for name, s in stats.items():
                self.assertEqual(s["wheels"], (0.0, 0.0), (sig, name))
                self.assertEqual(s["watchdog"], 0, f"{name}: stopped by the driver, not the watchdog")
            self.assertEqual(metrics(out)["stop_reason"], "interrupted")
            rc, text = check(scn, out)
            self.assertEqual(rc, 0, text)

    def test_a_replaying_link_is_caught_and_every_robot_stopped(self):
        scn = scenario("x80-goal.yaml")
        emu = Emulator(scn, report_every=0.1)
        proxy = UdpProxy(emu.port("solo"), "replay", after=3.0)  # the robot well on its way
        out = os.path.join(self.tmp.name, "replayed")
        try:
            # A replay is never silent: only the feedback's checks can end it,
            # and they must do it well inside the link timeout.
            r = subprocess.run([BINARY, "run", scn, "--backend", "x80", "--robot", "solo=" + proxy.address, "--out", out,
                                "--quiet", "--link-timeout", "2"], capture_output=True, text=True, timeout=60)
            stopped = emu.wait_report()["solo"]
        finally:
            proxy.close()
            emu.finish()
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("implausible feedback", r.stderr)
        self.assertGreater(proxy.replayed, 0)
        self.assertIsNotNone(proxy.stop_after_misbehaving, "the host sent a stop")
        self.assertLess(proxy.stop_after_misbehaving, 2.0, "within the link timeout")
        self.assertEqual(stopped["wheels"], (0.0, 0.0))
        m = metrics(out)
        self.assertEqual(m["stop_reason"], "link_lost")
        rc, text = check(scn, out)
        self.assertEqual(rc, 0, text)

    def test_a_robot_that_does_not_hear_the_stop_is_reported_with_exit_3(self):
        scn = scenario("x80-goal.yaml")
        emu = Emulator(scn, "--watchdog", "30", report_every=0.1)
        proxy = UdpProxy(emu.port("solo"), "drop_commands", after=2.0)
        out = os.path.join(self.tmp.name, "deaf")
        try:
            run = subprocess.Popen([BINARY, "run", scn, "--backend", "x80", "--robot", "solo=" + proxy.address,
                                    "--out", out, "--quiet"], stderr=subprocess.PIPE, text=True)
            time.sleep(2.5)
            run.send_signal(signal.SIGINT)
            _, err_run = run.communicate(timeout=20)
            moving = emu.wait_report()["solo"]
        finally:
            proxy.close()
            emu.finish()
        self.assertEqual(run.returncode, 3, err_run)
        self.assertIn("solo did not report standing still after 10 stops", err_run)
        self.assertIn("may still be moving", err_run)
        self.assertNotEqual(moving["wheels"], (0.0, 0.0), "the emulated robot really is still moving")

    def test_a_second_ctrl_c_forces_the_exit(self):
        scn = scenario("x80-goal.yaml")
        emu = Emulator(scn, "--watchdog", "30")
        proxy = UdpProxy(emu.port("solo"), "drop_commands", after=2.0)
        try:
            run = subprocess.Popen([BINARY, "run", scn, "--backend", "x80", "--robot", "solo=" + proxy.address,
                                    "--out", os.path.join(self.tmp.name, "forced"), "--quiet"],
                                   stderr=subprocess.PIPE, text=True)
            time.sleep(2.5)
            run.send_signal(signal.SIGINT)  # the stop goes out, and is not confirmed for a second
            time.sleep(0.3)
            run.send_signal(signal.SIGINT)
            _, err_run = run.communicate(timeout=20)
        finally:
            proxy.close()
            emu.finish()
        self.assertEqual(run.returncode, 130, err_run)
        self.assertNotIn("did not report standing still", err_run, "it did not wait out the tries")

    def test_ctrl_c_while_waiting_for_the_robots_ends_at_once(self):
        run = subprocess.Popen([BINARY, "run", scenario("x80-goal.yaml"), "--backend", "x80", "--robot",
                                "solo=127.0.0.1:9", "--ready-timeout", "120", "--out", self.tmp.name, "--quiet"],
                               stderr=subprocess.PIPE, text=True)
        time.sleep(1.0)
        run.send_signal(signal.SIGINT)
        _, err = run.communicate(timeout=20)
        self.assertEqual(run.returncode, 130, err)
        self.assertIn("interrupted while waiting for the robots", err)

    def test_a_serial_line_that_never_runs_dry_does_not_hold_the_host(self):
        master, slave = os.openpty()
        flooding = threading.Event()
        flooding.set()

        def flood():
            junk = bytes([0x5E, 0x02]) * 2048  # frame starts, never a frame
            while flooding.is_set():
                try:
                    os.write(master, junk)
                except (BlockingIOError, OSError):
                    time.sleep(0.001)

        os.set_blocking(master, False)
        writer = threading.Thread(target=flood, daemon=True)
        writer.start()
        try:
            r = subprocess.run([BINARY, "run", scenario("x80-goal.yaml"), "--backend", "x80", "--robot",
                                "solo=" + os.ttyname(slave), "--ready-timeout", "1", "--out", self.tmp.name, "--quiet"],
                               capture_output=True, text=True, timeout=60)
        finally:
            flooding.clear()
            writer.join(timeout=5)
            os.close(master)
            os.close(slave)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("no feedback within 1.0 s", r.stderr)

    def test_a_path_that_is_not_a_serial_device_is_never_written(self):
        scn = scenario("x80-goal.yaml")
        victim = os.path.join(self.tmp.name, "victim.yaml")
        with open(scn) as f, open(victim, "w") as g:
            g.write(f.read())
        before = open(victim, "rb").read()
        fifo = os.path.join(self.tmp.name, "fifo")
        os.mkfifo(fifo)
        cases = [(victim, "is a regular file, not a serial device"), (fifo, "is a FIFO"),
                 ("/dev/zero", "not a terminal"), (self.tmp.name, "is a directory")]
        for path, text in cases:
            r = subprocess.run([BINARY, "run", scn, "--backend", "x80", "--robot", "solo=" + path, "--out",
                                os.path.join(self.tmp.name, "out"), "--quiet", "--ready-timeout", "1"],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, (path, r.stderr))
            self.assertIn(text, r.stderr, path)
        self.assertEqual(open(victim, "rb").read(), before)
        r = subprocess.run([BINARY, "teleop", "--robot", victim, "--quiet"], capture_output=True, text=True,
                           timeout=30, stdin=subprocess.DEVNULL)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(open(victim, "rb").read(), before)

    def test_refuses_bad_mappings_and_silent_robots(self):
        scn = scenario("x80-platoon.yaml")
        cases = [
            (["--backend", "x80", "--robot", "leader=127.0.0.1:9"], 2, "no --robot NAME=ADDRESS for follower1"),
            (["--backend", "x80", "--robot", "nobody=127.0.0.1:9"], 2, "no robot 'nobody'"),
            (["--robot", "leader=127.0.0.1:9"], 2, "needs --backend x80"),
            (["--backend", "x80", "--robot", "leader=127.0.0.1:0"], 2, "bad port"),
            (["--backend", "x80", "--robot", "leader=127.0.0.1:9", "--robot", "follower1=127.0.0.1:9"], 2,
             "robot 'leader' is already at 127.0.0.1:9"),
            (["--backend", "x80", "--robot", "leader=no-such-host.invalid:10001", "--robot",
              "follower1=127.0.0.1:10", "--robot", "follower2=127.0.0.1:11"], 2, "cannot resolve 'no-such-host.invalid'"),
        ]
        for args, want, text in cases:
            r = subprocess.run([BINARY, "run", scn, *args, "--out", self.tmp.name, "--quiet"], capture_output=True,
                               text=True, timeout=30)
            self.assertEqual(r.returncode, want, (args, r.stderr))
            self.assertIn(text, r.stderr, args)
        # Nothing answers on the discard port: no feedback, exit 3, named.
        silent = ["--robot", "solo=127.0.0.1:9", "--ready-timeout", "0.5"]
        r = subprocess.run([BINARY, "run", scenario("x80-goal.yaml"), "--backend", "x80", *silent, "--out",
                            self.tmp.name, "--quiet"], capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("solo (udp://127.0.0.1:9)", r.stderr)


if __name__ == "__main__":
    BINARY, SOURCE = sys.argv[1], os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0]])
