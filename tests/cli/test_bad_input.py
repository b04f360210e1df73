#!/usr/bin/env python3
"""Input that cannot hurt: bad scenarios, maps and files are refused by
validate, run and new with exit status 2 and a message saying where, before
they cost time or memory. No assertion is on time: a process that hangs is
stopped by the subprocess timeout, which fails the test.

usage: test_bad_input.py FORMATION_CLI SOURCE_DIR
"""
import os
import re
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

CLI = SRC = None
ERROR_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): error: (?P<msg>.+)$", re.M)
ONE_ROBOT = "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"


def formation(*args, cwd=None):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120, cwd=cwd,
                          stdin=subprocess.DEVNULL)


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def white_png(width, height):
    """A whole 1-bit grey PNG of white pixels, compressed: small for its size."""
    line = b"\x00" + b"\xff" * ((width + 7) // 8)
    compressor = zlib.compressobj(9)
    packed = b"".join(compressor.compress(line) for _ in range(height)) + compressor.flush()
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 1, 0, 0, 0, 0)) +
            png_chunk(b"IDAT", packed) + png_chunk(b"IEND", b""))


class BadInput(unittest.TestCase):
    def setUp(self):
        self.dir_obj = tempfile.TemporaryDirectory()
        self.dir = self.dir_obj.name

    def tearDown(self):
        self.dir_obj.cleanup()

    def write(self, name, data):
        path = os.path.join(self.dir, name)
        with open(path, "wb" if isinstance(data, bytes) else "w") as f:
            f.write(data)
        return path

    def refused(self, *args, words, where=None):
        """Runs the CLI, which must exit 2 with an error containing `words`
        (at FILE:LINE:COLUMN `where` when given); returns the stderr."""
        p = formation(*args, cwd=self.dir)
        self.assertEqual(p.returncode, 2, f"{args}: {p.stdout}{p.stderr}")
        self.assertIn(words, p.stderr)
        self.assertNotIn("internal error", p.stderr)
        self.assertNotIn("runtime error", p.stderr)  # a sanitizer's report
        if where:
            self.assertIn(f"{where}: error:", p.stderr)
        return p.stderr

    # -------------------------------------------------------------- point 10

    def test_a_far_pose_is_refused_by_validate_and_run(self):
        path = self.write("far.yaml", "goal: {position: [5, 5]}\nrobots:\n  - pose: [1e308, 0, 0]\n")
        for args in (["validate", path], ["run", path, "--out", os.path.join(self.dir, "out")]):
            self.refused(*args, words="x and y must be within +-1e+06 m", where=f"{path}:3:11")

    def test_sub_normal_map_cells_are_refused_not_a_crash(self):
        self.write("white.png", white_png(8, 8))
        path = self.write("tiny.yaml", ONE_ROBOT + "world:\n  map: {image: white.png, size: [5e-324, 5e-324]}\n")
        self.refused("validate", path, words="they must be at least 1e-06 m", where=f"{path}:5:33")

    def test_a_goal_in_an_obstacle_says_the_nearest_free_point(self):
        path = self.write("goal.yaml", "goal: {position: [5, 0]}\nworld:\n  obstacles:\n"
                                       "    - circle: {center: [5, 0], radius: 1}\nrobots:\n  - pose: [0, 0, 0]\n")
        err = self.refused("validate", path, words="no robot can arrive at (5, 0)", where=f"{path}:1:18")
        m = re.search(r"the nearest free point is \((-?[0-9.]+), (-?[0-9.]+)\)", err)
        self.assertTrue(m, err)
        # Clear of the disc by a footprint (0.19 m), and not much farther.
        d = ((float(m[1]) - 5) ** 2 + float(m[2]) ** 2) ** 0.5
        self.assertGreaterEqual(d, 1.19 - 1e-9)
        self.assertLessEqual(d, 1.19 + 0.06)

    # -------------------------------------------------------------- point 11

    def test_a_huge_map_is_refused_from_its_header(self):
        self.write("huge.png", white_png(20000, 20000))
        path = self.write("huge.yaml", ONE_ROBOT + "world:\n  map: {image: huge.png, size: [100, 100]}\n")
        self.refused("validate", path, words="is 20000 x 20000 px; a map has at most 50000000 pixels",
                     where=f"{path}:5:16")

    def test_a_fifo_map_or_scenario_is_refused_not_waited_on(self):
        os.mkfifo(os.path.join(self.dir, "map.png"))
        path = self.write("fifo.yaml", ONE_ROBOT + "world:\n  map: {image: map.png, size: [10, 10]}\n")
        self.refused("validate", path, words="is not a regular file", where=f"{path}:5:16")
        os.mkfifo(os.path.join(self.dir, "scenario.yaml"))
        self.refused("validate", os.path.join(self.dir, "scenario.yaml"), words="it is not a regular file")
        self.refused("validate", "/dev/zero", words="it is not a regular file")

    def test_unreadable_scenarios_are_bad_input(self):
        self.refused("validate", self.dir, words="it is a directory")
        self.refused("validate", os.path.join(self.dir, "missing.yaml"), words="no such scenario file")
        self.refused("run", self.dir, "--out", os.path.join(self.dir, "out"), words="it is a directory")
        # A scenario larger than the limit is refused unread (a sparse file).
        big = os.path.join(self.dir, "big.yaml")
        with open(big, "wb") as f:
            f.truncate((64 << 20) + 1)
        self.refused("validate", big, words="at most 67108864 are read")
        if os.geteuid() != 0:  # root reads a file of any mode
            path = self.write("locked.yaml", ONE_ROBOT)
            os.chmod(path, 0)
            self.refused("validate", path, words="Permission denied")

    def test_new_does_not_overwrite_its_world(self):
        world = self.write("world.yaml", "goal: {position: [5, 0]}\nworld: {bounds: {min: [-10, -10], max: [10, 10]}}\n"
                                         "robots:\n  - pose: [0, 0, 0]\n")
        with open(world) as f:
            before = f.read()
        self.refused("new", "--world", world, "--robots", "3", "--out", world, "--quiet",
                     words="is the --world file itself")
        self.refused("new", "--world", world, "--robots", "3", "--out", os.path.join(self.dir, ".", "world.yaml"),
                     "--quiet", words="is the --world file itself")
        with open(world) as f:
            self.assertEqual(f.read(), before)
        # Elsewhere it writes one that validate loads.
        out = os.path.join(self.dir, "new.yaml")
        p = formation("new", "--world", world, "--robots", "3", "--out", out, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(formation("validate", out).returncode, 0)

    def test_new_refuses_more_robots_than_a_scenario_may_have_and_writes_nothing(self):
        out = os.path.join(self.dir, "many.yaml")
        self.refused("new", "--world", "open", "--robots", "1000001", "--out", out, "--quiet",
                     words="at most 1000000 robots are allowed")
        self.assertFalse(os.path.exists(out))

    # -------------------------------------------------------------- point 12

    def test_quoted_numbers_and_absurd_yaws_are_refused_where_they_are(self):
        cases = [
            ("goal: {position: [5, 5]}\nrobots:\n  - {count: \"3\", region: {min: [0, 0], max: [3, 3]}}\n",
             "3:13", "robots.0.count: expected a whole number, not text in quotes"),
            (ONE_ROBOT + "sim: {dt: \"0.1\"}\n", "4:11", "sim.dt: expected a number, not text in quotes"),
            ("goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 1e300]\n", "3:18",
             "robots.0.pose.2: the yaw 1e+300 must be within +-10000 degrees"),
            ("goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, .nan]\n", "3:18",
             "robots.0.pose.2: expected a finite number"),
            ("goal: {position: [5, 5]}\nrobots:\n  - {count: 2, region: {min: [0, 0], max: [3, 3]}, yaw: .inf}\n",
             "3:57", "robots.0.yaw: expected a finite number"),
        ]
        for k, (text, where, words) in enumerate(cases):
            with self.subTest(words=words):
                path = self.write(f"case{k}.yaml", text)
                self.refused("validate", path, words=words, where=f"{path}:{where}")

    def test_set_values_in_quotes_are_refused_against_the_set(self):
        path = self.write("ok.yaml", ONE_ROBOT)
        self.refused("validate", path, "--set", 'sim.dt="0.1"', words="not text in quotes",
                     where='--set sim.dt="0.1":1:1')

    # -------------------------------------------------------------- more of the kind

    def test_yaml_bombs_and_deep_nesting_are_refused(self):
        laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
            f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]\n" for i in range(1, 10))
        self.refused("validate", self.write("laughs.yaml", ONE_ROBOT + laughs), words="unknown key 'a0'")
        groups = ("goal: {position: [5, 5]}\nrobots:\n  - &r {count: 1000000, region: {min: [-1000000, -1000000], "
                  "max: [1000000, 1000000]}}\n" + "  - *r\n" * 1000)
        self.refused("validate", self.write("groups.yaml", groups), words="at most 1000000 are allowed in all")
        deep = ONE_ROBOT + "world: " + "[" * 100000 + "]" * 100000 + "\n"
        self.refused("validate", self.write("deep.yaml", deep), words="nests too deeply")

    def test_damaged_maps_are_refused(self):
        good = white_png(16, 16)
        damaged = bytearray(good)
        damaged[40] ^= 0xFF
        absurd = (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 0xFFFFFFFF, 0xFFFFFFFF, 8, 6, 0, 0, 0))
                  + png_chunk(b"IEND", b""))
        for name, data, words in (("cut.png", good[: len(good) // 2], "damaged or cut short"),
                                  ("crc.png", bytes(damaged), "damaged or cut short"),
                                  ("absurd.png", absurd, "4294967295 x 4294967295 px"),
                                  ("empty.png", b"", "it is empty")):
            with self.subTest(name=name):
                self.write(name, data)
                path = self.write(name + ".yaml", ONE_ROBOT + f"world:\n  map: {{image: {name}, size: [10, 10]}}\n")
                self.refused("validate", path, words=words)


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0], "-v"])
