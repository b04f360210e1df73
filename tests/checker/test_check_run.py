#!/usr/bin/env python3
"""tools/check_run.py catches what it is for: real runs of the CLI (a
thesis scenario, a bitmap world written here, a formation of five) pass,
and each fault planted into a copy of one fails with the message that names
it: a robot moved into an obstacle, a bitmap wall or another robot, a
sideways step, a speed above the drive limit, a wrong path length,
clearance, separation, arrival or arrival count, a truncated or garbled
file. Its PNG reader is compared with cairo's, pixel for pixel.

usage: test_check_run.py FORMATION_CLI SOURCE_DIR
"""
import ctypes
import ctypes.util
import json
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

CLI = SRC = CHECK = None
TMP = None
RUNS = {}

# A 6 x 4 m bitmap of 0.1 m cells, lower-left corner at (-1, -2): two bands
# of rock with a corridor between. The top band's lowest row is grey 127
# (dark enough to be rock), the row above the bottom band grey 128 (light
# enough to be free), so the luminance threshold decides what is a wall.
MAP_COLS, MAP_ROWS = 60, 40
BAND_COLS = range(15, 35)                 # x from 0.5 to 2.5 m
BAND_ROWS = (14, 15, 16, 23, 24, 25)      # y -0.6..-0.3 and 0.3..0.6 m
DARK_ROW, LIGHT_ROW = 22, 17              # y 0.2..0.3 (127), -0.3..-0.2 (128)

BITMAP_SCENARIO = """\
name: test/bitmap
seed: 1
sim: {dt: 0.1, max_time: 60, stop: first_arrived}
world:
  bounds: {min: [-1, -2], max: [5, 2]}
  map: {image: rock.png, size: [6, 4], origin: [-1, -2]}
  obstacles:
    - rect: {min: [-0.9, 1.5], max: [-0.6, 1.9]}
    - circle: {center: [4.7, -1.7], radius: 0.15}
goal: {position: [3.5, -0.05], tolerance: 0.1}
robots:
  - {name: over, pose: [-0.3, -0.05, 0]}
  - {name: under, pose: [0.0, -1.4, 0]}
controller:
  type: velocity_potential
  # The thesis' navigator drives straight along the band of rock (the
  # memory variant keeps off it), so the grey-127 row decides the clearance.
  params: {v_max: 0.4, omega_max: 0.5, variant: thesis}
"""
R = 0.19  # an X80's radius [m]


def png_chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


def png_filter(kind, line, prev, bpp):
    out = bytearray(len(line))
    for i in range(len(line)):
        a = line[i - bpp] if i >= bpp else 0
        b = prev[i]
        c = prev[i - bpp] if i >= bpp else 0
        if kind == 0:
            pred = 0
        elif kind == 1:
            pred = a
        elif kind == 2:
            pred = b
        elif kind == 3:
            pred = (a + b) >> 1
        else:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
        out[i] = (line[i] - pred) & 0xFF
    return bytes([kind]) + bytes(out)


def png_encode(width, height, color_type, depth, pixels, interlace=0, palette=None, trns=None, extra=b"",
               rng=None):
    """A PNG of pixels[y][x] (tuples of samples), each scanline filtered by a
    random filter, Adam7 when interlace."""
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[color_type]
    bpp = max(1, depth * channels // 8)
    rng = rng or random.Random(0)

    def pack(samples):
        if depth == 8:
            return bytes(samples)
        if depth == 16:
            return b"".join(struct.pack(">H", s) for s in samples)
        per, out = 8 // depth, bytearray()
        for i in range(0, len(samples), per):
            b = 0
            for k, s in enumerate(samples[i:i + per]):
                b |= s << (8 - depth * (k + 1))
            out.append(b)
        return bytes(out)

    def sub_image(x0, y0, dx, dy):
        xs, ys = range(x0, width, dx), range(y0, height, dy)
        if not len(xs) or not len(ys):
            return b""
        raw, prev = b"", bytes((len(xs) * depth * channels + 7) // 8)
        for y in ys:
            line = pack([s for x in xs for s in pixels[y][x]])
            raw += png_filter(rng.randrange(5), line, prev, bpp)
            prev = line
        return raw

    passes = ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
              (0, 1, 1, 2)) if interlace else ((0, 0, 1, 1),)
    data = b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, color_type,
                                                                   0, 0, interlace)) + extra
    if palette:
        data += png_chunk(b"PLTE", b"".join(bytes(c) for c in palette))
    if trns is not None:
        data += png_chunk(b"tRNS", trns)
    raw = b"".join(sub_image(*p) for p in passes)
    return data + png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b"")


def write_bitmap_world(d):
    grid = [[(255,)] * MAP_COLS for _ in range(MAP_ROWS)]
    for c in BAND_COLS:
        for r in BAND_ROWS:
            grid[MAP_ROWS - 1 - r][c] = (0,)
        grid[MAP_ROWS - 1 - DARK_ROW][c] = (127,)
        grid[MAP_ROWS - 1 - LIGHT_ROW][c] = (128,)
    with open(os.path.join(d, "rock.png"), "wb") as f:
        f.write(png_encode(MAP_COLS, MAP_ROWS, 0, 8, grid))
    path = os.path.join(d, "bitmap.yaml")
    with open(path, "w") as f:
        f.write(BITMAP_SCENARIO)
    return path


def run_cli(scenario, out, *extra):
    p = subprocess.run([CLI, "run", scenario, "--out", out, "--quiet", *extra], capture_output=True, text=True,
                       timeout=600)
    if p.returncode != 0:
        raise AssertionError(f"formation run {scenario} exited {p.returncode}: {p.stderr}")
    return out


def check(*args):
    p = subprocess.run([sys.executable, CHECK, *args], capture_output=True, text=True, timeout=600)
    lines = p.stdout.strip().splitlines()
    return p.returncode, (lines[-1] if lines else ""), p.stdout + p.stderr


class Copy:
    """A copy of a run to plant a fault in."""

    def __init__(self, name):
        self.dir = tempfile.mkdtemp(dir=TMP)
        shutil.rmtree(self.dir)
        shutil.copytree(RUNS[name], self.dir)
        with open(os.path.join(self.dir, "metrics.json")) as f:
            self.metrics = json.load(f)
        self.n = len(self.metrics["robots"])
        with open(os.path.join(self.dir, "trajectory.csv")) as f:
            lines = f.read().splitlines()
        # Comment lines before the header (a reader takes them), kept as they are.
        self.comments = [line for line in lines if line.startswith("#")]
        lines = lines[len(self.comments):]
        self.header = lines[0]
        self.rows = [line.split(",") for line in lines[1:]]

    def row(self, k, robot):
        return self.rows[k * self.n + robot]

    def pose(self, k, robot):
        return tuple(float(v) for v in self.row(k, robot)[2:5])

    def times(self):
        return len(self.rows) // self.n

    def k_of(self, t):
        return round(t / self.metrics["dt"])

    def set(self, k, robot, **values):
        row = self.row(k, robot)
        for key, v in values.items():
            row[["t", "robot", "x", "y", "theta", "v", "omega"].index(key)] = repr(float(v))

    def save(self, name_trajectory=True):
        """Writes the copy; metrics.json names the trajectory as written
        (name_trajectory False keeps the run's own size and CRC-32)."""
        data = ("".join(c + "\n" for c in self.comments) + self.header + "\n" +
                "".join(",".join(r) + "\n" for r in self.rows)).encode()
        with open(os.path.join(self.dir, "trajectory.csv"), "wb") as f:
            f.write(data)
        if name_trajectory and "trajectory_crc32" in self.metrics:
            self.metrics["trajectory_bytes"], self.metrics["trajectory_crc32"] = len(data), f"0x{zlib.crc32(data):08x}"
        with open(os.path.join(self.dir, "metrics.json"), "w") as f:
            json.dump(self.metrics, f, indent=2)
        return self.dir

    def park(self, robot, x, y):
        """The robot stands at (x, y) throughout: no motion to fault, only the place."""
        for k in range(self.times()):
            self.set(k, robot, x=x, y=y, v=0.0, omega=0.0)

    def shift_from(self, k, robot, dx, dy):
        """Every row of the robot from time k on moved by (dx, dy): one faulty step."""
        for kk in range(k, self.times()):
            x, y, _ = self.pose(kk, robot)
            self.set(kk, robot, x=x + dx, y=y + dy)


def arc_between(a, b, dt):
    """The command that carries pose a to pose b in dt, as real odometry is recorded."""
    turn = math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))
    half = 0.5 * turn
    dx, dy = b[0] - a[0], b[1] - a[1]
    chord = math.hypot(dx, dy)
    along = dx * math.cos(a[2] + half) + dy * math.sin(a[2] + half)
    arc = chord / (math.sin(half) / half if abs(half) > 1e-4 else 1.0 - half * half / 6.0)
    return (-arc if along < 0 else arc) / dt, turn / dt


class RealRuns(unittest.TestCase):
    def test_real_runs_pass_with_either_form_of_the_command(self):
        for name, scn in (("thesis", "thesis/ch8-one-obstacle.yaml"), ("bitmap", None), ("team", "thesis/ch9-platoon.yaml"),
                          ("thinned", "thesis/ch8-one-obstacle.yaml")):
            with self.subTest(run=name):
                rc, last, out = check(RUNS[name])
                self.assertEqual(rc, 0, out)
                self.assertTrue(last.startswith("ok: "), out)
                if scn:
                    rc, last, out = check(os.path.join(SRC, "scenarios", scn), RUNS[name], "--quiet")
                    self.assertEqual(rc, 0, out)
                    self.assertEqual(len(out.strip().splitlines()), 1, "--quiet prints the verdict alone")
        rc, last, out = check(os.path.join(TMP, "bitmap.yaml"), RUNS["bitmap"])
        self.assertEqual(rc, 0, out)
        self.assertIn("map 60x40 cells (140 occupied)", last, "the 127 grey row is rock, the 128 one free")

    def test_the_bitmap_world_decides_the_least_clearance(self):
        # The closest any footprint comes to anything is to the grey-127 row.
        rc, last, out = check(RUNS["bitmap"])
        self.assertEqual(rc, 0, out)
        with open(os.path.join(RUNS["bitmap"], "metrics.json")) as f:
            reported = json.load(f)["min_obstacle_clearance"]
        with open(os.path.join(TMP, "bitmap-light.yaml"), "w") as f:
            f.write(BITMAP_SCENARIO.replace("rock.png", "rock-light.png"))
        grid = [[(255,)] * MAP_COLS for _ in range(MAP_ROWS)]
        for c in BAND_COLS:
            for r in BAND_ROWS:
                grid[MAP_ROWS - 1 - r][c] = (0,)
        with open(os.path.join(TMP, "rock-light.png"), "wb") as f:
            f.write(png_encode(MAP_COLS, MAP_ROWS, 0, 8, grid))
        # Without that row, the same run is measured wrong.
        rc, last, out = check(os.path.join(TMP, "bitmap-light.yaml"), RUNS["bitmap"])
        self.assertEqual(rc, 1, out)
        self.assertIn(f"min_obstacle_clearance is {reported:.6f} m but the trajectory gives", last)


class PlantedFaults(unittest.TestCase):
    def fails(self, run_dir, *words, scenario=None, code=1):
        args = [scenario, run_dir] if scenario else [run_dir]
        rc, last, out = check(*args)
        self.assertEqual(rc, code, out)
        self.assertTrue(last.startswith("FAIL: "), out)
        for w in words:
            self.assertIn(w, last, out)
        self.assertNotIn("Traceback", out)
        return out

    def test_a_robot_moved_into_an_obstacle(self):
        c = Copy("thesis")
        k = c.times() // 2
        c.set(k, 0, x=3.0, y=0.1)  # the hexagon's centre
        self.fails(c.save(), "robot 0 (x80) overlaps obstacle 0 (polygon) by 0.7", f"at t={k * 0.1:.10g} s")

    def test_a_robot_moved_through_the_bounds_wall(self):
        c = Copy("thesis")
        c.park(0, -1.4, 0.0)
        self.fails(c.save(), "robot 0 (x80) overlaps the bounds' wall by 0.0900 m at t=0 s")

    def test_a_robot_moved_into_a_bitmap_wall(self):
        c = Copy("bitmap")
        c.park(0, 1.56, 0.45)  # inside the top band, 0.04 m into the cell (column 25, row 24)
        self.fails(c.save(), "robot 0 (over) overlaps a bitmap wall (map cell column 25, row 24 from the bottom; "
                             "image pixel (25, 15)) by 0.2300 m at t=0 s, at (1.5600, 0.4500)")

    def test_bitmap_walls_are_measured_exactly(self):
        # A disc across the top band's corner (0.5, 0.6) by 5 mm, where no
        # cell centre comes within its radius; then 1 mm clear of it.
        for gap, overlaps in ((-0.005, True), (0.001, False)):
            with self.subTest(gap=gap):
                c = Copy("bitmap")
                e = (R + gap) / math.sqrt(2.0)
                c.park(0, 0.5 - e, 0.6 + e)
                rc, last, out = check(c.save())
                self.assertEqual(rc, 1, out)  # the path length and the metrics no longer agree
                if overlaps:
                    self.assertIn("robot 0 (over) overlaps a bitmap wall (map cell column 15, row 25 from the "
                                  "bottom; image pixel (15, 14)) by 0.0050 m", last)
                else:
                    self.assertNotIn("overlaps", out)
        # The grey rows: 127 is rock, 128 is not.
        for y, words in ((0.2 - R + 0.005, f"row {DARK_ROW} from the bottom"), (-0.2 + R - 0.005, None)):
            with self.subTest(y=y):
                c = Copy("bitmap")
                c.park(0, 1.5, y)
                rc, last, out = check(c.save())
                self.assertEqual(rc, 1, out)
                if words:
                    self.assertIn("overlaps a bitmap wall", last)
                    self.assertIn(words, last)
                else:
                    self.assertNotIn("overlaps", out)

    def test_a_step_through_a_wall_between_clear_rows(self):
        c = Copy("bitmap")
        c.park(0, 1.5, -0.05)  # in the corridor, clear of both bands
        k = c.times() // 2
        for kk in range(k, c.times()):
            c.set(kk, 0, y=0.85)  # above the top band, clear of it
        self.fails(c.save(), "robot 0 (over) passes through a bitmap wall", f"between t={(k - 1) * 0.1:.10g} s and "
                                                                             f"t={k * 0.1:.10g} s")

    def test_a_robot_moved_into_another(self):
        c = Copy("team")
        k = c.times() // 2
        x, y, _ = c.pose(k, 0)
        c.set(k, 3, x=x - 0.3, y=y)
        self.fails(c.save(), "robot 0 (leader) overlaps robot 3 (follower3) by 0.0800 m", f"at t={k * 0.1:.10g} s")

    def test_a_sideways_step(self):
        c = Copy("thesis")
        k = 10
        _, _, th = c.pose(k, 0)
        c.shift_from(k, 0, -0.02 * math.sin(th), 0.02 * math.cos(th))
        self.fails(c.save(), "robot 0 (x80) moved sideways: 0.0200 m across its heading", f"at t={(k - 1) * 0.1:.10g} s")

    def test_a_crawl_of_a_tick_is_not_sideways_but_a_few_millimetres_are(self):
        # As real odometry records it: the command is the arc between the poses.
        for lateral, sim, sideways in ((0.0005, False, False), (0.005, False, True), (0.0005, True, True)):
            with self.subTest(lateral=lateral, backend_sim=sim):
                c = Copy("thesis")
                k = 10
                _, _, th = c.pose(k, 0)
                c.shift_from(k, 0, -lateral * math.sin(th), lateral * math.cos(th))
                v, w = arc_between(c.pose(k - 1, 0), c.pose(k, 0), 0.1)
                c.set(k - 1, 0, v=v, omega=w)
                c.metrics["backend"] = "sim" if sim else "x80"
                rc, last, out = check(c.save())
                self.assertEqual(rc, 1, out)  # the path length and final pose moved
                if sideways:
                    self.assertIn("moved sideways", last)
                else:
                    self.assertNotIn("sideways", out)
                    self.assertNotIn("command", out, "the command carries out the step")

    def test_a_command_above_the_drive_limit(self):
        c = Copy("thesis")
        c.set(20, 0, v=1.5)
        self.fails(c.save(), "robot 0 (x80) command v=1.5 m/s, omega=", "exceeds its drive limits 1 m/s, 6 rad/s",
                   "at t=2 s")

    def test_the_drive_limits_come_from_drive_keys_when_there_are_any(self):
        # The controller of ch8-one-obstacle asks for up to 0.4 m/s.
        c = Copy("thesis")
        for rb in c.metrics["robots"]:
            rb["drive_v_max"], rb["drive_omega_max"] = 0.3, 6.0
        self.fails(c.save(), "exceeds its drive limits 0.3 m/s, 6 rad/s")
        c = Copy("thesis")
        for rb in c.metrics["robots"]:
            rb["v_max"], rb["omega_max"] = 0.3, 0.5  # the controller's own
            rb["drive_v_max"], rb["drive_omega_max"] = 1.0, 6.0
        rc, last, out = check(c.save())
        self.assertEqual(rc, 0, out)

    def test_a_jump_faster_than_the_drive_allows(self):
        c = Copy("thesis")
        k = 30
        _, _, th = c.pose(k, 0)
        c.shift_from(k, 0, 0.2 * math.cos(th), 0.2 * math.sin(th))
        self.fails(c.save(), "robot 0 (x80) moved 0.2", "faster than its drive limit 1 m/s allows")

    def test_a_motion_its_command_does_not_explain(self):
        c = Copy("thesis")
        c.set(40, 0, v=0.05)
        self.fails(c.save(), "robot 0 (x80) moved", "but its command v=0.05 m/s", "at t=4 s")
        c = Copy("thesis")
        c.set(40, 0, omega=0.3)
        self.fails(c.save(), "robot 0 (x80) turned", "its command omega=0.3 rad/s turns 0.03 rad")

    def test_a_wrong_path_length(self):
        c = Copy("thesis")
        c.metrics["robots"][0]["path_length"] += 0.01
        self.fails(c.save(), "robot 0 (x80) path_length is", "but the trajectory gives")

    def test_a_wrong_clearance_or_separation(self):
        c = Copy("thesis")
        c.metrics["min_obstacle_clearance"] -= 0.002
        self.fails(c.save(), "min_obstacle_clearance is", "but the trajectory gives")
        c = Copy("team")
        c.metrics["min_robot_separation"] += 0.002
        self.fails(c.save(), "min_robot_separation is", "but the trajectory gives")

    def test_a_robot_reported_arrived_that_never_arrived(self):
        c = Copy("bitmap")
        over = c.metrics["robots"][0]
        self.assertFalse(over["arrived"])
        over["arrived"], over["arrival_time"] = True, c.metrics["sim_time"]
        c.metrics["arrived_count"], c.metrics["all_arrived"] = 2, True
        self.fails(c.save(), "robot 0 (over) is reported arrived at t=", "but never came within 0.1 m of its goal")

    def test_a_robot_that_arrived_reported_not_arrived(self):
        c = Copy("bitmap")
        under = c.metrics["robots"][1]
        under["arrived"], under["arrival_time"] = False, None
        c.metrics["arrived_count"] = 0
        self.fails(c.save(), "robot 1 (under) came within 0.1 m of its goal at", "but is reported not arrived")

    def test_a_wrong_arrival_time(self):
        for shift, words in ((-0.5, "but was not within 0.1 m of its goal then"),
                             (0.5, "before its arrival_time")):
            with self.subTest(shift=shift):
                c = Copy("thesis")
                c.metrics["robots"][0]["arrival_time"] = round(c.metrics["robots"][0]["arrival_time"] + shift, 1)
                self.fails(c.save(), "robot 0 (x80)", words)

    def test_a_wrong_arrived_count(self):
        c = Copy("team")
        c.metrics["arrived_count"] += 1
        self.fails(c.save(), "arrived_count is 2 but 1 robots are reported arrived")

    def test_a_wrong_step_count_or_final_pose(self):
        c = Copy("team")
        c.metrics["steps"] -= 1
        self.fails(c.save(), "the last rows are at", "but metrics.json has")
        c = Copy("team")
        c.metrics["robots"][2]["final_pose"][0] += 0.01
        self.fails(c.save(), "robot 2 (follower2) final_pose")

    def test_a_thinned_run_is_held_to_what_its_rows_allow(self):
        c = Copy("thinned")
        c.metrics["robots"][0]["path_length"] -= 0.05  # less than the rows' chords
        self.fails(c.save(), "path_length is", "at most")
        c = Copy("thinned")
        c.metrics["min_obstacle_clearance"] += 0.01  # more than a row shows
        self.fails(c.save(), "min_obstacle_clearance is", "at most")
        c = Copy("thinned")
        c.set(c.times() // 2, 0, x=3.0, y=0.1)
        self.fails(c.save(), "overlaps obstacle 0 (polygon)")

    def test_robot_counts_that_disagree(self):
        c = Copy("team")
        c.metrics["robots"].pop()
        self.fails(c.save(), "the scenario has 5 robots, metrics.json 4")


class BadInput(unittest.TestCase):
    def bad(self, run_dir, words, scenario=None):
        rc, last, out = check(*([scenario, run_dir] if scenario else [run_dir]))
        self.assertEqual(rc, 2, out)
        self.assertTrue(last.startswith("FAIL: "), out)
        self.assertIn(words, last)
        self.assertNotIn("Traceback", out)

    def edit_file(self, c, name, fn):
        c.save()
        path = os.path.join(c.dir, name)
        with open(path, "rb") as f:
            data = f.read()
        with open(path, "wb") as f:
            f.write(fn(data))
        return c.dir

    def test_a_truncated_trajectory(self):
        c = Copy("team")
        cut = lambda d: d[:len(d) // 2]  # noqa: E731
        self.bad(self.edit_file(c, "trajectory.csv", cut), "the last line is cut short")
        c = Copy("team")
        c.rows = c.rows[:-2]
        self.bad(c.save(), "trajectory.csv ends after 3 of 5 robots' rows")
        c = Copy("team")
        del c.rows[12]
        self.bad(c.save(), "trajectory.csv:14: robot 3 where robot 2 was expected")
        self.bad(self.edit_file(Copy("team"), "trajectory.csv", lambda d: b""), "trajectory.csv is empty")

    def test_a_garbled_trajectory(self):
        cases = [
            (lambda r: r[7].__setitem__(2, "1.2.3"), "trajectory.csv:9: '1.2.3' is not a number"),
            (lambda r: r[7].__setitem__(1, "one"), "trajectory.csv:9: 'one' is not a robot id"),
            (lambda r: r[7].__setitem__(4, "nan"), "trajectory.csv:9: theta is nan"),
            (lambda r: r[7].__setitem__(5, "inf"), "trajectory.csv:9: v is inf"),
            (lambda r: r[7].pop(), "trajectory.csv:9: 6 fields, not 7"),
            (lambda r: r[6].__setitem__(0, "0.05"), "trajectory.csv:8: t=0.05 among the rows of t=0.1"),
        ]
        for plant, words in cases:
            with self.subTest(words=words):
                c = Copy("team")
                plant(c.rows)
                self.bad(c.save(), words)
        c = Copy("team")
        c.header = "t,robot,x,y,yaw,v,omega"
        self.bad(c.save(), "trajectory.csv:1: the header is")
        self.bad(self.edit_file(Copy("team"), "trajectory.csv", lambda d: d.replace(b"0.", b"\xff.", 1)),
                 "is not text")

    def test_missing_and_garbled_metrics(self):
        c = Copy("team")
        c.save()
        os.remove(os.path.join(c.dir, "metrics.json"))
        self.bad(c.dir, "cannot read")
        self.bad(self.edit_file(Copy("team"), "metrics.json", lambda d: d[:100]), "is not valid JSON")
        c = Copy("team")
        c.metrics["min_robot_separation"] = float("nan")
        self.bad(c.save(), "min_robot_separation: nan is not a finite number")
        c = Copy("team")
        del c.metrics["robots"][1]["path_length"]
        self.bad(c.save(), "metrics.json: robots[1].has no 'path_length'")
        c = Copy("team")
        c.save()
        os.remove(os.path.join(c.dir, "trajectory.csv"))
        self.bad(c.dir, "cannot read")
        self.bad(os.path.join(TMP, "no-such-run"), "is not a run directory")

    def test_files_of_two_runs_or_of_an_unfinished_one(self):
        c = Copy("team")
        run = c.metrics["run_id"]
        self.assertEqual(c.comments, [], "trajectory.csv starts with its header")
        # Another run's trajectory: one row differs by a millimetre.
        c.set(1, 0, x=float(c.row(1, 0)[2]) + 0.001)
        self.bad(c.save(name_trajectory=False), f"is not the one metrics.json of run {run} names")
        c = Copy("team")
        del c.metrics["trajectory_bytes"], c.metrics["trajectory_crc32"]
        self.bad(c.save(), f"metrics.json of run {run} names no trajectory.csv")
        c = Copy("team")
        self.bad(self.edit_file(c, "scenario.yaml", lambda d: d.replace(run.encode(), b"00000000deadbeef", 1)),
                 f"metrics.json is of run {run} but scenario.yaml of run 00000000deadbeef")
        c = Copy("team")
        c.metrics["complete"] = False
        self.bad(c.save(), "complete is False, not true: the run did not finish")
        # Written before runs had ids and a completion mark: checked without them.
        c = Copy("team")
        for key in ("run_id", "complete", "trajectory_bytes", "trajectory_crc32"):
            del c.metrics[key]
        rc, last, out = check(self.edit_file(c, "scenario.yaml", lambda d: d.split(b"\n", 1)[1]))
        self.assertEqual(rc, 0, out)

    def test_an_unreadable_map(self):
        c = Copy("bitmap")
        c.save()
        png = os.path.join(TMP, "rock.png")
        with open(png, "rb") as f:
            good = f.read()
        damaged = good[:40] + bytes([good[40] ^ 0xFF]) + good[41:]
        for name, data, words in (("missing.png", None, "cannot read the map image"),
                                  ("text.png", b"not an image", "not a PNG file"),
                                  ("cut.png", good[:60], "cut short"),
                                  ("damaged.png", damaged, "fails its CRC")):
            with self.subTest(map=name):
                if data is not None:
                    with open(os.path.join(c.dir, name), "wb") as f:
                        f.write(data)
                scn = os.path.join(c.dir, "scenario-" + name + ".yaml")
                with open(scn, "w") as f:
                    f.write(BITMAP_SCENARIO.replace("rock.png", name))
                self.bad(c.dir, words, scenario=scn)

    def test_a_bad_scenario_and_bad_usage(self):
        c = Copy("team")
        c.save()
        scn = os.path.join(c.dir, "bad.yaml")
        with open(scn, "w") as f:
            f.write("robots: [{pose: [0, 0, 0]}\n")
        self.bad(c.dir, "is not valid YAML", scenario=scn)
        with open(scn, "w") as f:
            f.write("robots:\n  - pose: [0, zero, 0]\n")
        self.bad(c.dir, "robots.0.pose.1: expected a number, found 'zero'", scenario=scn)
        rc, last, out = check()
        self.assertEqual(rc, 2, out)
        self.assertIn("usage", out)
        rc, last, out = check(RUNS["team"], "--strict")
        self.assertEqual(rc, 2, out)


class PngReader(unittest.TestCase):
    """The checker's PNG reader against cairo, which the simulator loads maps with."""

    @classmethod
    def setUpClass(cls):
        name = ctypes.util.find_library("cairo") or "libcairo.so.2"
        cls.cairo = c = ctypes.CDLL(name)
        c.cairo_image_surface_create_from_png.restype = ctypes.c_void_p
        c.cairo_image_surface_create_from_png.argtypes = [ctypes.c_char_p]
        for f in ("cairo_surface_status", "cairo_image_surface_get_width", "cairo_image_surface_get_height",
                  "cairo_image_surface_get_stride", "cairo_image_surface_get_format"):
            getattr(c, f).argtypes = [ctypes.c_void_p]
            getattr(c, f).restype = ctypes.c_int
        c.cairo_image_surface_get_data.argtypes = [ctypes.c_void_p]
        c.cairo_image_surface_get_data.restype = ctypes.POINTER(ctypes.c_ubyte)
        c.cairo_surface_flush.argtypes = [ctypes.c_void_p]
        c.cairo_surface_destroy.argtypes = [ctypes.c_void_p]

    def cairo_pixels(self, path):
        c = self.cairo
        s = c.cairo_image_surface_create_from_png(path.encode())
        try:
            self.assertEqual(c.cairo_surface_status(s), 0, f"cairo cannot read {path}")
            c.cairo_surface_flush(s)
            w, h = c.cairo_image_surface_get_width(s), c.cairo_image_surface_get_height(s)
            stride, fmt = c.cairo_image_surface_get_stride(s), c.cairo_image_surface_get_format(s)
            buf = bytes(c.cairo_image_surface_get_data(s)[:stride * h])
        finally:
            c.cairo_surface_destroy(s)
        has_alpha = fmt == 0  # CAIRO_FORMAT_ARGB32; else RGB24
        rows = []
        for y in range(h):
            row = []
            for x in range(w):
                px = int.from_bytes(buf[y * stride + 4 * x:y * stride + 4 * x + 4], "little")
                row.append(((px >> 24) & 0xFF if has_alpha else 255, (px >> 16) & 0xFF, (px >> 8) & 0xFF,
                            px & 0xFF))
            rows.append(row)
        return has_alpha, rows

    def test_every_kind_of_png_reads_as_cairo_reads_it(self):
        sys.dont_write_bytecode = True  # no __pycache__ in the source tree
        sys.path.insert(0, os.path.join(SRC, "tools"))
        import check_run
        rng = random.Random(7)
        kinds = 0
        for color_type, depths in ((0, (1, 2, 4, 8, 16)), (2, (8, 16)), (3, (1, 2, 4, 8)), (4, (8, 16)),
                                   (6, (8, 16))):
            for depth in depths:
                for interlace in (0, 1):
                    for transparent in ((False,) if color_type in (4, 6) else (False, True)):
                        w, h = rng.randint(1, 21), rng.randint(1, 17)
                        top = (1 << depth) - 1
                        channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[color_type]
                        palette = trns = None
                        if color_type == 3:
                            size = rng.randint(1, top + 1)
                            palette = [tuple(rng.randrange(256) for _ in range(3)) for _ in range(size)]
                            pixels = [[(rng.randrange(size),) for _ in range(w)] for _ in range(h)]
                            if transparent:
                                trns = bytes(rng.choice((0, 127, 128, 255, rng.randrange(256)))
                                             for _ in range(rng.randint(1, size)))
                        else:
                            def sample():
                                if depth == 8:  # often at the thresholds
                                    return rng.choice((0, 127, 128, 255, rng.randrange(256)))
                                return rng.randrange(top + 1)
                            pixels = [[tuple(sample() for _ in range(channels)) for _ in range(w)] for _ in range(h)]
                            if transparent:
                                key = pixels[rng.randrange(h)][rng.randrange(w)]
                                trns = b"".join(struct.pack(">H", v) for v in key)
                        # A gamma chunk, which cairo ignores, on every other image.
                        extra = png_chunk(b"gAMA", struct.pack(">I", 90910)) if rng.random() < 0.5 else b""
                        data = png_encode(w, h, color_type, depth, pixels, interlace, palette, trns, extra, rng)
                        path = os.path.join(TMP, f"kind-{color_type}-{depth}-{interlace}-{int(transparent)}.png")
                        with open(path, "wb") as f:
                            f.write(data)
                        with self.subTest(png=os.path.basename(path)):
                            has_alpha, want = self.cairo_pixels(path)
                            img = check_run.PngImage(data, path)
                            self.assertEqual(img.has_alpha, has_alpha)
                            got = [[img.argb(px) for px in row] for row in img.rows()]
                            self.assertEqual(got, want)
                            cols, rows, occ = check_run.load_png_occupancy(path)
                            flat = [check_run.pixel_occupied(has_alpha, want[h - 1 - r][c])
                                    for r in range(rows) for c in range(cols)]
                            self.assertEqual([bool(v) for v in occ], flat)
                        kinds += 1
        self.assertEqual(kinds, 2 * (5 * 2 + 2 * 2 + 4 * 2 + 2 + 2))


def setUpModule():
    global TMP
    TMP = tempfile.mkdtemp(prefix="check-run-test-")
    thesis = os.path.join(SRC, "scenarios", "thesis", "ch8-one-obstacle.yaml")
    RUNS["thesis"] = run_cli(thesis, os.path.join(TMP, "run-thesis"))
    RUNS["thinned"] = run_cli(thesis, os.path.join(TMP, "run-thinned"), "--record-every", "4")
    RUNS["bitmap"] = run_cli(write_bitmap_world(TMP), os.path.join(TMP, "run-bitmap"))
    RUNS["team"] = run_cli(os.path.join(SRC, "scenarios", "thesis", "ch9-platoon.yaml"), os.path.join(TMP, "run-team"))


def tearDownModule():
    shutil.rmtree(TMP, ignore_errors=True)


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    CHECK = os.path.join(SRC, "tools", "check_run.py")
    unittest.main(argv=[sys.argv[0], "-v"])
