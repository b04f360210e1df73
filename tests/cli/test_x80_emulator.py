#!/usr/bin/env python3
"""`formation x80-emulator` spoken to over UDP by a separate implementation
of the protocol, written here from its description (thesis appendix M):
frames, the CRC shift register, the keep-alive and its acknowledgement, the
three feedback streams, the wheels driven through the encoders, the
watchdog, garbage and unknown messages, Ctrl-C.

usage: test_x80_emulator.py FORMATION_BINARY SOURCE_DIR
"""
import os
import signal
import socket
import struct
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from x80_emulator_process import EmulatorProcess  # noqa: E402

BINARY = None


def crc8(data, reg=0):
    for b in data:
        for _ in range(8):
            feedback = (b ^ reg) & 1
            reg >>= 1
            if feedback:
                reg ^= 0x8C
            b >>= 1
    return reg


def frame(data_id, payload=b"", device=1):
    body = bytes([device, 0, data_id, len(payload)]) + bytes(payload)
    return b"\x5e\x02" + body + bytes([crc8(body)]) + b"\x5e\x0d"


def parse(datagram):
    """(device, id, payload) of a whole, good frame, else None."""
    if len(datagram) < 9 or datagram[:2] != b"\x5e\x02" or datagram[-2:] != b"\x5e\x0d":
        return None
    length = datagram[5]
    if len(datagram) != 9 + length or crc8(datagram[2:6 + length]) != datagram[6 + length]:
        return None
    return datagram[2], datagram[4], datagram[6:6 + length]


class Link:
    def __init__(self, port):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.connect(("127.0.0.1", port))
        self.sock.settimeout(0.05)

    def __del__(self):
        self.sock.close()

    def send(self, data_id, payload=b""):
        self.sock.send(frame(data_id, payload))

    def collect(self, seconds, keep_alive=False, drive=None):
        frames, end, next_ping = [], time.time() + seconds, 0.0
        while time.time() < end:
            if keep_alive and time.time() >= next_ping:
                self.send(255, b"\x01")
                if drive:
                    for wheel, ticks in enumerate(drive):
                        self.send(26, struct.pack("<Bh", wheel, ticks))
                next_ping = time.time() + 0.1
            try:
                f = parse(self.sock.recv(2048))
                assert f is not None, "a bad frame from the emulator"
                frames.append(f)
            except socket.timeout:
                pass
        return frames


def motor(frames):
    m = [f for f in frames if f[1] == 123]
    return [struct.unpack("<12H4HB", f[2]) for f in m]


class X80EmulatorTest(unittest.TestCase):
    def test_answers_like_an_x80(self):
        emu = EmulatorProcess(BINARY, "--watchdog", "0.7")
        try:
            link = Link(emu.port("x80"))
            link.send(255, b"\x01")
            acks = [f for f in link.collect(0.3) if f[1] == 255]
            self.assertEqual(acks[0], (0, 255, b"\x01"), "the keep-alive is acknowledged to the host")

            link.send(127)  # every stream
            frames = link.collect(0.6, keep_alive=True)
            sizes = {f[1]: len(f[2]) for f in frames if f[1] != 255}
            self.assertEqual(sizes, {123: 33, 124: 37, 125: 40})
            sensor = [f for f in frames if f[1] == 125][-1][2]
            self.assertEqual(list(sensor[:6]), [255] * 6, "open floor: no sonar echo")
            ir1 = struct.unpack_from("<H", sensor, 24)[0]
            self.assertLess(ir1 * 3.0 / 4095, 0.4, "open floor: no infrared return")
            per_stream = len([f for f in frames if f[1] == 123])
            self.assertTrue(6 <= per_stream <= 18, f"about 20 Hz: {per_stream} motor packets in 0.6 s")

            # Left +300 ticks/s, right -300 (its encoder runs the other way): forward.
            before = motor(frames)[-1]
            moving = link.collect(1.0, keep_alive=True, drive=(300, -300))
            after = motor(moving)[-1]
            left = (after[12] - before[12]) % 32767
            right = (before[14] - after[14]) % 32767
            self.assertTrue(200 < left < 400, f"left encoder moved {left}")
            self.assertTrue(200 < right < 400, f"right encoder moved {right}")
            self.assertEqual(after[16] & 0x03, 0x02, "encoder 2 counting down")

            # Silence longer than the watchdog: it stops, and stops talking.
            time.sleep(1.0)
            link.collect(0.1)
            self.assertEqual(link.collect(0.4), [], "no feedback after the watchdog tripped")
            # Spoken to again, it streams again, the motors still stopped.
            again = motor(link.collect(0.5, keep_alive=True))
            self.assertGreater(len(again), 2)
            self.assertEqual(again[-1][12], again[0][12], "stopped by the watchdog until told to move")
            self.assertEqual(again[-1][13], 0)

            # Garbage, a frame with a bad CRC and an unknown message are survived.
            link.sock.send(b"\x00\x5e\x02garbage\x5e")
            bad = bytearray(frame(255, b"\x01"))
            bad[6] ^= 0x40
            link.sock.send(bytes(bad))
            link.send(99, b"\x01\x02")
            self.assertTrue(any(f[1] == 255 for f in link.collect(0.4, keep_alive=True)))
        finally:
            code, stats, _, err = emu.finish()
        self.assertEqual(code, 0, err)
        s = stats["x80"]
        self.assertGreaterEqual(s["ignored"], 1, s)
        self.assertGreater(s["dropped"], 0, s)
        self.assertEqual(s["watchdog"], 1, s)

    def test_plays_a_scenarios_robots_on_consecutive_ports(self):
        emu = EmulatorProcess(BINARY, "--scenario", "thesis/ch10-x80-one-obstacle")
        try:
            ports = sorted(emu.port(name) for name in emu.addresses)
            self.assertEqual(len(ports), 3)
            self.assertEqual(ports, list(range(ports[0], ports[0] + 3)))
            link = Link(ports[0])
            link.send(125)
            self.assertTrue(any(f[1] == 125 for f in link.collect(0.5, keep_alive=True)))
        finally:
            code, _, _, err = emu.finish()
        self.assertEqual(code, 0, err)

    def test_answers_the_host_it_locked_to_and_no_one_else(self):
        emu = EmulatorProcess(BINARY, "--peer-timeout", "0.5")
        try:
            host, thief = Link(emu.port("x80")), Link(emu.port("x80"))
            host.send(127)
            self.assertTrue(host.collect(0.3, keep_alive=True), "the first to talk is answered")
            stolen = []
            for _ in range(6):  # the host talks on; a local process writes too
                thief.send(255, b"\x01")
                thief.send(127)
                thief.send(26, struct.pack("<Bh", 0, 900))
                self.assertTrue(host.collect(0.1, keep_alive=True), "the host keeps its robot")
                stolen += thief.collect(0.01)
            self.assertEqual(stolen, [], "no replies to the hijacker")
            # Silent for longer than the peer timeout, the host lets the robot go.
            time.sleep(0.7)
            thief.send(255, b"\x01")
            self.assertTrue(thief.collect(0.3), "a new host is answered once the old one is gone")
        finally:
            code, stats, _, err = emu.finish()
        self.assertEqual(code, 0, err)
        self.assertGreaterEqual(stats["x80"]["foreign"], 18)
        self.assertEqual(stats["x80"]["wheels"], (0.0, 0.0), "the hijacker's drive command was not taken")

    def test_warns_when_listening_beyond_loopback(self):
        emu = subprocess.Popen([BINARY, "x80-emulator", "--listen", "0.0.0.0:0", "--quiet"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
        try:
            self.assertIn("udp://0.0.0.0:", emu.stdout.readline())
        finally:
            emu.send_signal(signal.SIGINT)
            _, err = emu.communicate(timeout=10)
        self.assertEqual(emu.returncode, 0, err)
        self.assertIn("not on loopback", err)

    def test_a_port_in_use_is_a_usage_error(self):
        emu = EmulatorProcess(BINARY)
        try:
            r = subprocess.run([BINARY, "x80-emulator", "--listen", emu.addresses["x80"]], capture_output=True,
                               text=True, timeout=30)
        finally:
            emu.finish()
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("cannot listen on", r.stderr)

    def test_refuses_bad_options(self):
        for args in (["--loss", "1.5"], ["--listen", "nowhere:99999"], ["--robot", "r1"],
                     ["--scenario", "no-such-scenario"]):
            r = subprocess.run([BINARY, "x80-emulator", *args], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn("error", r.stderr)


if __name__ == "__main__":
    BINARY = sys.argv[1]
    unittest.main(argv=[sys.argv[0]])
