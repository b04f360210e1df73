#!/usr/bin/env python3
"""`formation teleop` against `formation x80-emulator`: a joystick stood in
for by a FIFO (Linux joystick events, 8 bytes each) moves the robot while
the dead-man button is held and stops it when the button is released, the
input ends, goes out of step (stray bytes) or falls silent; keys through
stdin move it while they keep coming. What the robot does is read from the
emulator's own reports of its wheels while teleop runs.

usage: test_x80_teleop.py FORMATION_BINARY SOURCE_DIR
"""
import os
import struct
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from x80_emulator_process import EmulatorProcess  # noqa: E402

BINARY = None
BUTTON, AXIS, INIT = 0x01, 0x02, 0x80


def js_event(value, kind, number, t_ms=0):
    return struct.pack("<IhBB", t_ms, value, kind, number)


def Emulator():
    return EmulatorProcess(BINARY, report_every=0.05)


def final(emu):
    code, stats, _, err = emu.finish()
    assert code == 0, err
    return stats["x80"]


class TeleopTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.fifo = os.path.join(self.tmp.name, "js0")
        os.mkfifo(self.fifo)

    def tearDown(self):
        self.tmp.cleanup()

    def start_joystick(self, emu, *extra):
        teleop = subprocess.Popen([BINARY, "teleop", "--robot", "x80=" + emu.addresses["x80"], "--joystick", self.fifo,
                                   "--max-speed", "0.3", *extra],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        js = open(self.fifo, "wb", buffering=0)
        # The state on opening, as the kernel sends it: button up, stick centred.
        js.write(js_event(0, BUTTON | INIT, 0) + js_event(0, AXIS | INIT, 0) + js_event(0, AXIS | INIT, 1))
        self.assertIn("ready", teleop.stdout.readline())
        return teleop, js

    def end_joystick(self, teleop, js):
        js.close()
        out, err = teleop.communicate(timeout=10)
        self.assertEqual(teleop.returncode, 0, err)
        return out

    def test_the_dead_man_button_moves_and_stops_the_robot(self):
        emu = Emulator()
        # A FIFO may be silent while the stick is held: no input timeout here.
        teleop, js = self.start_joystick(emu, "--input-timeout", "30")
        # Full stick forward without the dead-man: nothing.
        js.write(js_event(-32767, AXIS, 1))
        time.sleep(0.6)
        self.assertEqual(emu.wait_report()["x80"]["wheels"], (0.0, 0.0))
        # Held: it goes.
        js.write(js_event(1, BUTTON, 0))
        time.sleep(1.2)
        self.assertGreater(emu.wait_report()["x80"]["wheels"][0], 0.2)
        # Released, the stick still forward: it stops; the host stays alive.
        js.write(js_event(0, BUTTON, 0))
        time.sleep(0.3)
        s = emu.wait_report()["x80"]
        self.assertIsNone(teleop.poll(), "teleop runs on")
        self.assertEqual(s["wheels"], (0.0, 0.0))
        self.assertEqual(s["watchdog"], 0, "stopped by the dead-man, not the watchdog")
        self.assertTrue(0.15 < s["x"] < 0.5, f"moved {s['x']} m in about 1.2 s at 0.3 m/s")
        self.end_joystick(teleop, js)
        final(emu)

    def test_stray_bytes_then_a_release_stop_the_robot(self):
        emu = Emulator()
        teleop, js = self.start_joystick(emu, "--input-timeout", "30")
        js.write(js_event(1, BUTTON, 0, 100) + js_event(-32767, AXIS, 1, 120))  # held, full forward
        time.sleep(0.5)
        self.assertGreater(emu.wait_report()["x80"]["wheels"][0], 0.2)
        # Three stray bytes put the stream out of step; the release after them must still count.
        js.write(b"\xff\x00\x7f" + js_event(0, BUTTON, 0, 900))
        time.sleep(0.3)
        s = emu.wait_report()["x80"]
        self.assertIsNone(teleop.poll(), "teleop runs on")
        self.assertEqual(s["wheels"], (0.0, 0.0))
        self.assertEqual(s["watchdog"], 0)
        # Back in step: a fresh press and the stick moved again move it again.
        js.write(js_event(1, BUTTON, 0, 1500) + js_event(-32767, AXIS, 1, 1510))
        time.sleep(0.4)
        self.assertGreater(emu.wait_report()["x80"]["wheels"][0], 0.2)
        self.end_joystick(teleop, js)
        final(emu)

    def test_a_joystick_fifo_that_stays_open_but_silent_stops_the_robot(self):
        emu = Emulator()
        teleop, js = self.start_joystick(emu)  # the default timeout for a FIFO: 0.5 s
        js.write(js_event(1, BUTTON, 0) + js_event(-32767, AXIS, 1))
        time.sleep(0.25)
        self.assertGreater(emu.wait_report()["x80"]["wheels"][0], 0.2)
        time.sleep(1.0)  # the writer hangs, the FIFO open
        s = emu.wait_report()["x80"]
        self.assertIsNone(teleop.poll(), "teleop runs on")
        self.assertEqual(s["wheels"], (0.0, 0.0))
        self.assertEqual(s["watchdog"], 0, "stopped by teleop, not the board's watchdog")
        out = self.end_joystick(teleop, js)
        self.assertIn("no joystick input for 0.5 s", out)
        final(emu)

    def test_input_that_ends_stops_the_robot(self):
        emu = Emulator()
        teleop, js = self.start_joystick(emu, "--input-timeout", "30")
        js.write(js_event(1, BUTTON, 0) + js_event(-32767, AXIS, 0))  # dead-man held, full left
        time.sleep(1.0)
        js.close()  # the joystick is unplugged
        out, _ = teleop.communicate(timeout=10)
        s = final(emu)
        self.assertEqual(teleop.returncode, 0)
        self.assertIn("input ended", out)
        self.assertEqual(s["wheels"], (0.0, 0.0))
        self.assertEqual(s["watchdog"], 0)
        self.assertGreater(s["theta"], 0.3, "it turned left while held")

    def test_keys_move_the_robot_while_they_keep_coming(self):
        emu = Emulator()
        teleop = subprocess.Popen([BINARY, "teleop", "--robot", emu.addresses["x80"], "--key-timeout", "0.4"],
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertIn(b"ready", teleop.stdout.readline())
        for _ in range(10):
            teleop.stdin.write(b"w")
            teleop.stdin.flush()
            time.sleep(0.1)
        time.sleep(0.8)  # no key: it stops
        s = emu.wait_report()["x80"]
        self.assertIsNone(teleop.poll(), "teleop runs on")
        teleop.stdin.write(b"q")
        teleop.stdin.flush()
        out, err = teleop.communicate(timeout=10)
        self.assertEqual(teleop.returncode, 0, err)
        self.assertIn(b"quit", out)
        self.assertEqual(s["wheels"], (0.0, 0.0))
        self.assertEqual(s["watchdog"], 0)
        self.assertGreater(s["x"], 0.15)
        final(emu)


if __name__ == "__main__":
    BINARY = sys.argv[1]
    unittest.main(argv=[sys.argv[0]])
