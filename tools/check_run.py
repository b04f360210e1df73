#!/usr/bin/env python3
"""Re-check one `formation run` from its outputs alone, independently of the
program that made it.

usage: check_run.py SCENARIO.yaml RUN_DIR [--quiet]
       check_run.py RUN_DIR [--quiet]          (uses RUN_DIR/scenario.yaml)

Reads the scenario's world (bounds, polygon, circle and rect obstacles, the
bitmap map), RUN_DIR/metrics.json and RUN_DIR/trajectory.csv, and checks:

  - no footprint (a disc of the robot's radius) overlaps an obstacle, the
    bounds' walls, an occupied cell of the bitmap map (the exact distance
    from the disc's centre to each occupied square near it), or another
    robot (pairs found on a spatial grid, so thousands of robots are cheap);
  - every command is within the robot's drive limits (drive_v_max and
    drive_omega_max when metrics.json has them, else v_max and omega_max),
    and no robot moves or turns between two rows faster than they allow;
  - a differential drive moves along its heading: over one step the
    displacement lies along the mean of the two headings, and its length,
    direction and turn are those the row's command (v, omega) gives over dt;
  - the metrics agree with the trajectory: min_obstacle_clearance,
    min_robot_separation, each robot's path_length, arrived, arrival_time
    and final_pose, arrived_count, all_arrived, the collision totals, the
    number of robots, steps and sim_time, and the stop_reason;
  - the trajectory is whole: a row per robot at t = 0 and at every recorded
    step, sorted by t then robot, finite numbers, starting at the scenario's
    poses;
  - the files are of one run, finished: trajectory.csv is the one
    metrics.json names (trajectory_bytes, trajectory_crc32), the scenario's
    first line, when it carries a run id ("# run_id: ..."), carries
    metrics.json's run_id, and its "complete" is true (runs written before
    these fields existed have none, and are checked without).

A trajectory written with --record-every K > 1 is checked as far as the
rows allow: speeds and turns against the limits over each gap, footprints
at every row, and the metrics within the bounds the gaps leave open; the
per-step motion tests need rows one dt apart. docs/checking-runs.md has the
tolerances and why.

The verdict is the last line printed: `ok: N robots, ...` and exit 0, or
`FAIL: what, which robot, when, where` and exit 1 (the most serious failure;
without --quiet the first 40 failures are listed above it). Unreadable or malformed
inputs (a missing file, a bad row, a non-finite number, a map that cannot be
decoded) give a FAIL line naming the file and exit 2.

Bitmap maps are decoded by the small PNG reader below (zlib from the
standard library, no other package). It reproduces what the simulator gets
from cairo 1.16 and libpng: palette and grey expanded, tRNS turned into
alpha, 16-bit samples cut to their high byte, then cairo's premultiplied
ARGB32 (or RGB24 without alpha), and the simulator's rule on it: a pixel is
occupied when alpha >= 0.5 and its un-premultiplied luminance is < 0.5. A
general image library would hand back its own conversions instead (Pillow's
16-bit grey to 8 bits has clipped in some versions and scaled in others, and
it keeps tRNS as a per-mode "transparency" value), so the exact pixels would
have to be rebuilt from raw samples around it anyway; the reader is about
250 lines, needs no package beyond PyYAML, checks every CRC, names a damaged
file, and the tests compare it with cairo pixel for pixel.
"""
import json
import math
import os
import sys
import zlib
from array import array

try:
    import yaml
except ImportError:  # pragma: no cover
    print("FAIL: check_run needs PyYAML (Debian package python3-yaml)")
    sys.exit(2)

# libyaml's parser when PyYAML has it (Debian's does): the pure Python one
# takes seconds over a scenario of thousands of robots.
SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

# --- Tolerances (docs/checking-runs.md says why each is what it is) -------

# Overlap of a footprint with an obstacle, a wall or another robot [m]: the
# simulator never carries out a motion that overlaps (it stalls the robot),
# so anything beyond rounding is a fault.
EPS_OVERLAP = 1e-6
# Reported and recomputed clearance, separation, path length and final pose
# when every step is recorded: the same arithmetic on the same doubles [m].
EPS_METRIC = 1e-6
# Distance to a goal that is too close to its tolerance to call [m].
EPS_GOAL = 1e-9
# Speed and turn rate above a limit, relative: rounding only.
EPS_LIMIT_REL = 1e-9
# A step's length and turn against its command: exact arcs, so rounding only.
EPS_CHORD = 1e-7   # m
EPS_TURN = 1e-7    # rad
# Sideways component of a step. Real robots report odometry in ticks of
# 0.67 mm (an X80's 800 ticks per turn of a 0.17 m wheel), several samples a
# step, so a step can show a tick or two across its heading (a crawl of a
# tick is nearly all sideways), and a heading a tick off (2.2 mrad over the
# 0.31 m between the wheels) turns a long step's chord by a fraction of a
# per cent: up to 2 mm plus 1 % of the step. A run that says it is
# simulated (metrics "backend": "sim") moves in exact arcs and is held to
# rounding.
LATERAL_ABS = 2e-3
LATERAL_REL = 0.01
LATERAL_ABS_SIM = 1e-6
LATERAL_REL_SIM = 1e-6
# The comment line that carries a run's id in trajectory.csv and scenario.yaml.
RUN_ID_PREFIX = "# run_id: "
# Times in trajectory.csv are printed with 10 significant digits.
EPS_TIME_REL = 1e-9

# Footprint radius of each robot model the scenario can name [m].
MODEL_RADIUS = {"x80": 0.19}

HEADER = ["t", "robot", "x", "y", "theta", "v", "omega"]

# Failure classes, most serious first: the verdict names the first.
OVERLAP, SWEEP, LIMIT, MOTION, RECORD, METRIC = range(6)
MAX_LISTED = 40


class InputError(Exception):
    """An input that cannot be read or is malformed: no verdict on the run."""


def wrap(a):
    """The angle in (-pi, pi]."""
    if -math.pi < a <= math.pi:
        return a
    r = math.fmod(a + math.pi, 2.0 * math.pi)
    if r <= 0.0:
        r += 2.0 * math.pi
    return r - math.pi


def sinc(x):
    return 1.0 - x * x / 6.0 if abs(x) < 1e-4 else math.sin(x) / x


def box_distance(x0, y0, x1, y1, px, py):
    dx = max(x0 - px, 0.0, px - x1)
    dy = max(y0 - py, 0.0, py - y1)
    return math.hypot(dx, dy)


def segment_distance(px, py, ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0.0 else min(1.0, max(0.0, ((px - ax) * dx + (py - ay) * dy) / l2))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def point_in_polygon(px, py, pts):
    inside = False
    n = len(pts)
    j = n - 1
    for i in range(n):
        xi, yi = pts[i]
        xj, yj = pts[j]
        if (yi > py) != (yj > py) and xj + (py - yj) * (xi - xj) / (yi - yj) > px:
            inside = not inside
        j = i
    return inside


def chessboard_distance(field, cols, rows):
    """In place: 0 stays 0 (occupied), every other cell becomes its
    chessboard distance to the nearest 0, capped at 255."""
    for r in range(rows):
        base = r * cols
        for c in range(cols):
            i = base + c
            v = field[i]
            if v == 0:
                continue
            if c > 0:
                v = min(v, field[i - 1] + 1)
            if r > 0:
                up = i - cols
                v = min(v, field[up] + 1)
                if c > 0:
                    v = min(v, field[up - 1] + 1)
                if c + 1 < cols:
                    v = min(v, field[up + 1] + 1)
            field[i] = min(v, 255)
    for r in range(rows - 1, -1, -1):
        base = r * cols
        for c in range(cols - 1, -1, -1):
            i = base + c
            v = field[i]
            if v == 0:
                continue
            if c + 1 < cols:
                v = min(v, field[i + 1] + 1)
            if r + 1 < rows:
                dn = i + cols
                v = min(v, field[dn] + 1)
                if c > 0:
                    v = min(v, field[dn - 1] + 1)
                if c + 1 < cols:
                    v = min(v, field[dn + 1] + 1)
            field[i] = min(v, 255)


# --- PNG ------------------------------------------------------------------

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# Samples per pixel by colour type, and the bit depths each allows.
PNG_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
PNG_DEPTHS = {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16), 6: (8, 16)}
ADAM7 = ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2))


def _unfilter(data, pos, height, stride, bpp, name):
    """The filtered scanlines at data[pos:], undone; returns (rows, new pos)."""
    rows = []
    prev = bytearray(stride)
    for _ in range(height):
        if pos + 1 + stride > len(data):
            raise InputError(f"{name}: the image data is cut short")
        kind = data[pos]
        line = bytearray(data[pos + 1:pos + 1 + stride])
        pos += 1 + stride
        if kind == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 0xFF
        elif kind == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 0xFF
        elif kind == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 0xFF
        elif kind == 4:
            for i in range(stride):
                if i >= bpp:
                    a, c = line[i - bpp], prev[i - bpp]
                else:
                    a = c = 0
                b = prev[i]
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 0xFF
        elif kind != 0:
            raise InputError(f"{name}: unknown scanline filter {kind}")
        rows.append(line)
        prev = line
    return rows, pos


def _samples(line, width, depth, channels):
    """A scanline's samples as a list of ints."""
    n = width * channels
    if depth == 8:
        return list(line[:n])
    if depth == 16:
        return [(line[2 * i] << 8) | line[2 * i + 1] for i in range(n)]
    per = 8 // depth
    mask = (1 << depth) - 1
    out = []
    for i in range(n):
        out.append((line[i // per] >> (8 - depth * (1 + i % per))) & mask)
    return out


def _premultiply(a, c):
    # cairo's multiply_alpha, rounding as cairo does.
    t = a * c + 0x80
    return (t + (t >> 8)) >> 8


class PngImage:
    """A decoded PNG as cairo 1.16 loads it: `has_alpha` (ARGB32, else
    RGB24) and, per pixel, (a, r, g, b) with colour premultiplied by alpha."""

    def __init__(self, data, name):
        if data[:8] != PNG_SIGNATURE:
            raise InputError(f"{name}: not a PNG file")
        pos = 8
        header = None
        palette = None
        trns = None
        idat = []
        seen_iend = False
        while pos < len(data):
            if pos + 8 > len(data):
                raise InputError(f"{name}: a chunk is cut short")
            length = int.from_bytes(data[pos:pos + 4], "big")
            kind = data[pos + 4:pos + 8]
            body = data[pos + 8:pos + 8 + length]
            crc = data[pos + 8 + length:pos + 12 + length]
            if len(body) != length or len(crc) != 4:
                raise InputError(f"{name}: the {kind.decode('latin-1')} chunk is cut short")
            pos += 12 + length
            critical = not (kind[0] & 0x20)
            if zlib.crc32(kind + body) != int.from_bytes(crc, "big"):
                if critical:
                    raise InputError(f"{name}: the {kind.decode('latin-1')} chunk fails its CRC")
                continue  # libpng drops an ancillary chunk with a bad CRC
            if kind == b"IHDR":
                if length != 13:
                    raise InputError(f"{name}: bad IHDR")
                header = body
            elif header is None:
                raise InputError(f"{name}: the first chunk is not IHDR")
            elif kind == b"PLTE":
                if length % 3 or length == 0 or length > 768:
                    raise InputError(f"{name}: bad palette")
                palette = [tuple(body[i:i + 3]) for i in range(0, length, 3)]
            elif kind == b"tRNS":
                trns = body
            elif kind == b"IDAT":
                idat.append(body)
            elif kind == b"IEND":
                seen_iend = True
                break
            elif critical:
                raise InputError(f"{name}: unknown critical chunk {kind.decode('latin-1')}")
        if header is None:
            raise InputError(f"{name}: no IHDR chunk")
        if not idat:
            raise InputError(f"{name}: no image data")
        if not seen_iend:
            raise InputError(f"{name}: no IEND chunk (the file is cut short)")
        w = int.from_bytes(header[0:4], "big")
        h = int.from_bytes(header[4:8], "big")
        depth, ctype, comp, filt, interlace = header[8:13]
        if w == 0 or h == 0 or w > 0x7FFFFFFF or h > 0x7FFFFFFF:
            raise InputError(f"{name}: the image is empty")
        if ctype not in PNG_CHANNELS or depth not in PNG_DEPTHS[ctype] or comp or filt or interlace > 1:
            raise InputError(f"{name}: unsupported PNG (colour type {ctype}, depth {depth})")
        if ctype == 3 and palette is None:
            raise InputError(f"{name}: a palette image without PLTE")
        try:
            raw = zlib.decompress(b"".join(idat))
        except zlib.error as e:
            raise InputError(f"{name}: the image data does not decompress ({e})") from None
        channels = PNG_CHANNELS[ctype]
        bits = depth * channels
        bpp = max(1, bits // 8)
        self.width, self.height = w, h
        self.depth, self.color_type = depth, ctype
        # Scanlines by pass: one pass, or Adam7's seven sub-images.
        passes = ADAM7 if interlace else ((0, 0, 1, 1),)
        grid = [[None] * w for _ in range(h)] if interlace else None
        lines = None
        pos = 0
        for x0, y0, dx, dy in passes:
            pw = (w - x0 + dx - 1) // dx if w > x0 else 0
            ph = (h - y0 + dy - 1) // dy if h > y0 else 0
            if pw == 0 or ph == 0:
                continue
            stride = (pw * bits + 7) // 8
            rows, pos = _unfilter(raw, pos, ph, stride, bpp, name)
            if not interlace:
                lines = [_samples(r, w, depth, channels) for r in rows]
                break
            for k, r in enumerate(rows):
                s = _samples(r, pw, depth, channels)
                y = y0 + k * dy
                for j in range(pw):
                    grid[y][x0 + j * dx] = tuple(s[j * channels:(j + 1) * channels])
        if interlace:
            lines = [[v for px in row for v in px] for row in grid]
        self._lines = lines
        self._channels = channels
        # tRNS: one grey or RGB value made transparent, or an alpha per palette entry.
        self._key = None
        self._palette_alpha = None
        if trns is not None:
            if ctype == 0 and len(trns) >= 2:
                self._key = (int.from_bytes(trns[0:2], "big"),)
            elif ctype == 2 and len(trns) >= 6:
                self._key = tuple(int.from_bytes(trns[i:i + 2], "big") for i in (0, 2, 4))
            elif ctype == 3:
                self._palette_alpha = bytes(trns[:len(palette)])
        self._palette = palette
        self.has_alpha = ctype in (4, 6) or self._key is not None or bool(self._palette_alpha)

    def _to8(self, v):
        # 16 bits cut to the high byte (png_set_strip_16); 1, 2, 4 bits scaled up.
        d = self.depth
        if d == 8:
            return v
        if d == 16:
            return v >> 8
        return v * 255 // ((1 << d) - 1)

    def argb(self, px):
        """One pixel's samples (a tuple) as cairo stores it: (a, r, g, b), premultiplied."""
        ct = self.color_type
        if ct == 3:
            i = px[0]
            r, g, b = self._palette[i] if i < len(self._palette) else (0, 0, 0)
            pa = self._palette_alpha
            a = pa[i] if pa is not None and i < len(pa) else 255
        elif ct == 0:
            r = g = b = self._to8(px[0])
            a = 0 if self._key is not None and px == self._key else 255
        elif ct == 2:
            r, g, b = (self._to8(v) for v in px)
            a = 0 if self._key is not None and px == self._key else 255
        elif ct == 4:
            r = g = b = self._to8(px[0])
            a = self._to8(px[1])
        else:
            r, g, b, a = (self._to8(v) for v in px)
        if not self.has_alpha:
            return 255, r, g, b
        if a == 0:
            return 0, 0, 0, 0
        if a != 255:
            r, g, b = _premultiply(a, r), _premultiply(a, g), _premultiply(a, b)
        return a, r, g, b

    def rows(self):
        """Each image row, top first, as a list of pixel sample tuples."""
        n = self._channels
        for line in self._lines:
            yield [tuple(line[i:i + n]) for i in range(0, len(line), n)]


def pixel_occupied(has_alpha, argb):
    """The simulator's rule (world/occupancy_map.cpp) on one cairo pixel."""
    pa, pr, pg, pb = argb
    a = pa / 255.0 if has_alpha else 1.0
    r, g, b = pr / 255.0, pg / 255.0, pb / 255.0
    lum = (0.2126 * r + 0.7152 * g + 0.0722 * b) / a if a > 0.0 else 1.0
    return a >= 0.5 and lum < 0.5


def load_png_occupancy(path):
    """(cols, rows, occupied): occupied[row * cols + col] is 1 for an
    occupied cell, row 0 the image's bottom line."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"cannot read the map image {path}: {e.strerror}") from None
    img = PngImage(data, f"map image {path}")
    w, h = img.width, img.height
    occ = bytearray(w * h)
    verdict = {}
    for y, pixels in enumerate(img.rows()):
        base = (h - 1 - y) * w  # image rows run top-down, map rows bottom-up
        for x, px in enumerate(pixels):
            o = verdict.get(px)
            if o is None:
                o = verdict[px] = 1 if pixel_occupied(img.has_alpha, img.argb(px)) else 0
            if o:
                occ[base + x] = 1
    return w, h, occ


# --- The world --------------------------------------------------------------

class OccupancyMap:
    """The bitmap's occupied cells, in blocks of BLOCK x BLOCK cells: the
    occupied cells on the edge of rock (the only ones an outside point can
    be nearest to) listed per block, and each block's chessboard distance to
    the nearest block holding rock, to skip the free space."""

    BLOCK = 8

    def __init__(self, cols, rows, occ, origin, size):
        self.cols, self.rows, self.occ = cols, rows, occ
        self.ox, self.oy = origin
        self.sx, self.sy = size
        self.cw, self.ch = self.sx / cols, self.sy / rows
        self.cmin = min(self.cw, self.ch)
        self.x1, self.y1 = self.ox + self.sx, self.oy + self.sy
        B = self.BLOCK
        self.bcols, self.brows = (cols + B - 1) // B, (rows + B - 1) // B
        self.blocks = [[] for _ in range(self.bcols * self.brows)]
        rock = bytearray(self.bcols * self.brows)
        to01 = bytes.maketrans(b"\x00\x01", b"01")
        bits = [int(bytes(occ[r * cols:(r + 1) * cols]).translate(to01)[::-1] or b"0", 2) for r in range(rows)]
        full = (1 << cols) - 1
        self.occupied_count = 0
        for r in range(rows):
            m = bits[r]
            if not m:
                continue
            self.occupied_count += bin(m).count("1")
            up = bits[r + 1] if r + 1 < rows else 0
            down = bits[r - 1] if r > 0 else 0
            # Occupied with a free (or outside) 4-neighbour.
            edge = m & ~(up & down & (m << 1) & (m >> 1) & full)
            # Every block holding rock, for the free-space field.
            mm = m
            while mm:
                low = mm & -mm
                c = low.bit_length() - 1
                rock[(r // B) * self.bcols + c // B] = 1
                mm &= ~(((1 << B) - 1) << (c - c % B))
            y0 = self.oy + r * self.ch
            y1 = y0 + self.ch
            while edge:
                low = edge & -edge
                c = low.bit_length() - 1
                edge ^= low
                x0 = self.ox + c * self.cw
                self.blocks[(r // B) * self.bcols + c // B].append((x0, y0, x0 + self.cw, y1, c, r))
        field = bytearray(0 if v else 255 for v in rock)
        chessboard_distance(field, self.bcols, self.brows)
        self.free_blocks = field

    def occupied(self, c, r):
        return 0 <= c < self.cols and 0 <= r < self.rows and self.occ[r * self.cols + c] != 0

    def signed_distance(self, x, y, cap):
        """Distance from (x, y) to the nearest occupied cell, negative inside
        one (as deep as the nearest side of that cell, as the simulator
        measures it); min(that, cap)."""
        fc = math.floor((x - self.ox) / self.cw)
        fr = math.floor((y - self.oy) / self.ch)
        if 0 <= fc < self.cols and 0 <= fr < self.rows and self.occ[fr * self.cols + fc]:
            x0 = self.ox + fc * self.cw
            y0 = self.oy + fr * self.ch
            return min(cap, -min(x - x0, x0 + self.cw - x, y - y0, y0 + self.ch - y))
        B = self.BLOCK
        outside = box_distance(self.ox, self.oy, self.x1, self.y1, x, y)
        if outside >= cap:
            return cap
        bc = min(max(fc, 0), self.cols - 1) // B
        br = min(max(fr, 0), self.rows - 1) // B
        k = self.free_blocks[br * self.bcols + bc]
        if k == 255 and self.occupied_count == 0:
            return cap
        if k >= 1 and (k - 1) * B * self.cmin >= cap:
            return cap
        best = cap
        best2 = cap * cap
        bw, bh = B * self.cw, B * self.ch
        if best == math.inf:
            c0, c1, r0, r1 = 0, self.bcols - 1, 0, self.brows - 1
        else:
            c0 = max(0, math.floor((x - best - self.ox) / bw))
            c1 = min(self.bcols - 1, math.floor((x + best - self.ox) / bw))
            r0 = max(0, math.floor((y - best - self.oy) / bh))
            r1 = min(self.brows - 1, math.floor((y + best - self.oy) / bh))
        for r in range(r0, r1 + 1):
            by0 = self.oy + r * bh
            for c in range(c0, c1 + 1):
                cells = self.blocks[r * self.bcols + c]
                if not cells:
                    continue
                bx0 = self.ox + c * bw
                dx = bx0 - x if x < bx0 else (x - bx0 - bw if x > bx0 + bw else 0.0)
                dy = by0 - y if y < by0 else (y - by0 - bh if y > by0 + bh else 0.0)
                if dx * dx + dy * dy >= best2:
                    continue
                for x0, y0, x1, y1, _, _ in cells:
                    dx = x0 - x if x < x0 else (x - x1 if x > x1 else 0.0)
                    dy = y0 - y if y < y0 else (y - y1 if y > y1 else 0.0)
                    d2 = dx * dx + dy * dy
                    if d2 < best2:
                        best2 = d2
                        best = math.hypot(dx, dy)
        return best

    def nearest_cell(self, x, y, reach):
        """(distance, col, row) of the nearest occupied cell within reach, or None."""
        best = None
        c0 = max(0, math.floor((x - reach - self.ox) / self.cw))
        c1 = min(self.cols - 1, math.floor((x + reach - self.ox) / self.cw))
        r0 = max(0, math.floor((y - reach - self.oy) / self.ch))
        r1 = min(self.rows - 1, math.floor((y + reach - self.oy) / self.ch))
        for r in range(r0, r1 + 1):
            for c in range(c0, c1 + 1):
                if self.occ[r * self.cols + c]:
                    x0, y0 = self.ox + c * self.cw, self.oy + r * self.ch
                    d = box_distance(x0, y0, x0 + self.cw, y0 + self.ch, x, y)
                    if best is None or d < best[0]:
                        best = (d, c, r)
        return best


class World:
    """The static world of a scenario, with the signed distance the
    simulator measures clearance by: to the nearest polygon edge, circle,
    wall or occupied cell, negative inside a polygon or circle or cell, or
    outside the bounds."""

    CELL = 0.5

    def __init__(self, polygons, circles, bounds, occmap):
        self.polygons = polygons      # [(label, [(x, y), ...])]
        self.circles = circles        # [(label, cx, cy, r)]
        self.bounds = bounds          # (x0, y0, x1, y1) or None
        self.map = occmap
        self.has_geometry = bool(polygons or circles or bounds or occmap)
        self.edges = []
        for k, (_, pts) in enumerate(polygons):
            for i in range(len(pts)):
                (ax, ay), (bx, by) = pts[i], pts[(i + 1) % len(pts)]
                self.edges.append((ax, ay, bx, by, k))
        self.poly_boxes = [(min(p[0] for p in pts), min(p[1] for p in pts), max(p[0] for p in pts),
                            max(p[1] for p in pts)) for _, pts in polygons]
        self._build_grid()

    def _build_grid(self):
        boxes = [(min(ax, bx), min(ay, by), max(ax, bx), max(ay, by)) for ax, ay, bx, by, _ in self.edges]
        boxes += [(cx - r, cy - r, cx + r, cy + r) for _, cx, cy, r in self.circles]
        self.items = boxes
        if not boxes:
            self.grid = None
            return
        x0 = min(b[0] for b in boxes)
        y0 = min(b[1] for b in boxes)
        x1 = max(b[2] for b in boxes)
        y1 = max(b[3] for b in boxes)
        w, h = x1 - x0, y1 - y0
        # Cells of CELL metres, coarser where that would make more than a
        # million of them.
        cell = max(self.CELL, math.sqrt(w * h / 1e6), w / 4000.0, h / 4000.0)
        cols = int(w / cell) + 2
        rows = int(h / cell) + 2
        self.gx0, self.gy0, self.gcell, self.gcols, self.grows = x0, y0, cell, cols, rows
        self.gx1, self.gy1 = x0 + cols * cell, y0 + rows * cell
        cells = [[] for _ in range(cols * rows)]
        polys = [[] for _ in range(cols * rows)]

        def span(bx0, by0, bx1, by1):
            c0 = min(cols - 1, max(0, int((bx0 - x0) / cell)))
            c1 = min(cols - 1, max(0, int((bx1 - x0) / cell)))
            r0 = min(rows - 1, max(0, int((by0 - y0) / cell)))
            r1 = min(rows - 1, max(0, int((by1 - y0) / cell)))
            return [r * cols + c for r in range(r0, r1 + 1) for c in range(c0, c1 + 1)]

        # Per cell the edges as (ax, ay, bx - ax, by - ay, 1 / length^2) and
        # the circles as (cx, cy, r), ready for the distance loop.
        circles = [[] for _ in range(cols * rows)]
        ne = len(self.edges)
        for i, b in enumerate(boxes):
            if i < ne:
                ax, ay, bx, by, _ = self.edges[i]
                l2 = (bx - ax) ** 2 + (by - ay) ** 2
                item, where = (ax, ay, bx - ax, by - ay, 1.0 / l2 if l2 > 0.0 else 0.0), cells
            else:
                _, cx, cy, r = self.circles[i - ne]
                item, where = (cx, cy, r), circles
            for k in span(*b):
                where[k].append(item)
        for k, b in enumerate(self.poly_boxes):
            for j in span(*b):
                polys[j].append(k)
        self.grid = cells
        self.grid_circles = circles
        self.grid_polys = polys
        field = bytearray(0 if (cells[i] or circles[i] or polys[i]) else 255 for i in range(cols * rows))
        chessboard_distance(field, cols, rows)
        self.grid_free = field

    def _polygon_depth(self, k, x, y):
        pts = self.polygons[k][1]
        n = len(pts)
        return min(segment_distance(x, y, *pts[i], *pts[(i + 1) % n]) for i in range(n))

    def signed_distance(self, x, y, cap=math.inf):
        """min(signed distance to the static world, cap) [m]."""
        best = cap
        b = self.bounds
        if b is not None:
            if b[0] <= x <= b[2] and b[1] <= y <= b[3]:
                best = min(best, x - b[0], b[2] - x, y - b[1], b[3] - y)
            else:
                best = min(best, -box_distance(b[0], b[1], b[2], b[3], x, y))
        if self.grid is not None:
            cols, cell = self.gcols, self.gcell
            inside = self.gx0 <= x < self.gx1 and self.gy0 <= y < self.gy1
            if inside:
                c = int((x - self.gx0) / cell)
                r = int((y - self.gy0) / cell)
                home = min(r, self.grows - 1) * cols + min(c, cols - 1)
                k = self.grid_free[home]
                lb = (k - 1) * cell if k >= 1 else 0.0
                # Inside a polygon the depth to its boundary counts as negative.
                for p in self.grid_polys[home]:
                    px0, py0, px1, py1 = self.poly_boxes[p]
                    if px0 <= x <= px1 and py0 <= y <= py1 and point_in_polygon(x, y, self.polygons[p][1]):
                        best = min(best, -self._polygon_depth(p, x, y))
            else:
                lb = box_distance(self.gx0, self.gy0, self.gx1, self.gy1, x, y)
            if lb < best:
                if best == math.inf:
                    c0, c1, r0, r1 = 0, cols - 1, 0, self.grows - 1
                else:
                    c0 = max(0, int(math.floor((x - best - self.gx0) / cell)))
                    c1 = min(cols - 1, int(math.floor((x + best - self.gx0) / cell)))
                    r0 = max(0, int(math.floor((y - best - self.gy0) / cell)))
                    r1 = min(self.grows - 1, int(math.floor((y + best - self.gy0) / cell)))
                # Squared distances to edges (an edge in several cells is
                # measured again, which costs less than remembering it).
                best2 = best * best if best > 0.0 else 0.0
                near = best2
                for r in range(r0, r1 + 1):
                    k0 = r * cols
                    for c in range(c0, c1 + 1):
                        for ax, ay, ex, ey, il2 in self.grid[k0 + c]:
                            px, py = x - ax, y - ay
                            t = (px * ex + py * ey) * il2
                            if t < 0.0:
                                t = 0.0
                            elif t > 1.0:
                                t = 1.0
                            qx, qy = px - t * ex, py - t * ey
                            d2 = qx * qx + qy * qy
                            if d2 < near:
                                near = d2
                        for cx, cy, cr in self.grid_circles[k0 + c]:
                            d = math.hypot(x - cx, y - cy) - cr
                            if d < best:
                                best = d
                if near < best2:
                    best = min(best, math.sqrt(near))
        if self.map is not None:
            best = min(best, self.map.signed_distance(x, y, best))
        return best

    def describe(self, x, y, radius):
        """What the disc at (x, y) overlaps most, in words, and by how much."""
        worst = None

        def consider(depth, what):
            nonlocal worst
            if worst is None or depth > worst[0]:
                worst = (depth, what)

        b = self.bounds
        if b is not None:
            if b[0] <= x <= b[2] and b[1] <= y <= b[3]:
                consider(radius - min(x - b[0], b[2] - x, y - b[1], b[3] - y), "the bounds' wall")
            else:
                consider(radius + box_distance(*b, x, y), "the bounds' wall (outside the arena)")
        for k, (label, pts) in enumerate(self.polygons):
            d = self._polygon_depth(k, x, y)
            consider(radius + d if point_in_polygon(x, y, pts) else radius - d, label)
        for label, cx, cy, r in self.circles:
            consider(radius - (math.hypot(x - cx, y - cy) - r), label)
        if self.map is not None:
            fc = math.floor((x - self.map.ox) / self.map.cw)
            fr = math.floor((y - self.map.oy) / self.map.ch)
            if self.map.occupied(fc, fr):
                depth = radius - self.map.signed_distance(x, y, math.inf)
                c, r = fc, fr
            else:
                near = self.map.nearest_cell(x, y, radius)
                depth, c, r = (radius - near[0], near[1], near[2]) if near else (-math.inf, 0, 0)
            consider(depth, f"a bitmap wall (map cell column {c}, row {r} from the bottom; "
                            f"image pixel ({c}, {self.map.rows - 1 - r}))")
        return worst


# --- Reading the inputs ----------------------------------------------------------

def number(v, what, positive=False):
    if isinstance(v, bool) or v is None:
        raise InputError(f"{what}: expected a number, found {v!r}")
    if isinstance(v, str):
        try:
            v = float(v)
        except ValueError:
            raise InputError(f"{what}: expected a number, found {v!r}") from None
    if not isinstance(v, (int, float)):
        raise InputError(f"{what}: expected a number, found {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise InputError(f"{what}: {v} is not a finite number")
    if positive and v <= 0.0:
        raise InputError(f"{what}: {v} must be > 0")
    return v


def point(v, what):
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise InputError(f"{what}: expected [x, y], found {v!r}")
    return number(v[0], f"{what}.0"), number(v[1], f"{what}.1")


def mapping(v, what):
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise InputError(f"{what}: expected a mapping, found {v!r}")
    return v


def rect(v, what):
    v = mapping(v, what)
    (x0, y0), (x1, y1) = point(v.get("min"), f"{what}.min"), point(v.get("max"), f"{what}.max")
    return x0, y0, x1, y1


def goal_of(v, what):
    if v is None:
        return None
    v = mapping(v, what)
    gx, gy = point(v.get("position"), f"{what}.position")
    tol = number(v["tolerance"], f"{what}.tolerance", positive=True) if "tolerance" in v else 0.1
    return gx, gy, tol


class Scenario:
    def __init__(self, path):
        self.path = path
        try:
            with open(path, encoding="utf-8") as f:
                doc = yaml.load(f, Loader=SafeLoader)
        except OSError as e:
            raise InputError(f"cannot read the scenario {path}: {e.strerror}") from None
        except (yaml.YAMLError, UnicodeDecodeError) as e:
            raise InputError(f"the scenario {path} is not valid YAML: {str(e).splitlines()[0]}") from None
        doc = mapping(doc, f"scenario {path}")
        sim = mapping(doc.get("sim"), "sim")
        self.dt = number(sim["dt"], "sim.dt", positive=True) if "dt" in sim else 0.1
        self.max_time = number(sim["max_time"], "sim.max_time", positive=True) if "max_time" in sim else 300.0
        ctrl = mapping(doc.get("controller"), "controller")
        self.controller = str(ctrl.get("type", "velocity_potential"))
        default_stop = "leader_arrived" if self.controller == "leader_follower" else "all_arrived"
        self.stop = str(sim.get("stop", default_stop))
        form = mapping(doc.get("formation"), "formation")
        self.leader = form.get("leader")
        self.goal = goal_of(doc.get("goal"), "goal")
        world = mapping(doc.get("world"), "world")
        self.bounds = rect(world["bounds"], "world.bounds") if world.get("bounds") is not None else None
        self.polygons, self.circles = [], []
        obstacles = world.get("obstacles") or []
        if not isinstance(obstacles, list):
            raise InputError("world.obstacles: expected a list")
        for i, ob in enumerate(obstacles):
            what = f"world.obstacles.{i}"
            ob = mapping(ob, what)
            if "polygon" in ob:
                pts = ob["polygon"]
                if not isinstance(pts, list) or len(pts) < 3:
                    raise InputError(f"{what}.polygon: expected a list of [x, y] vertices")
                self.polygons.append((f"obstacle {i} (polygon)",
                                      [point(p, f"{what}.polygon.{k}") for k, p in enumerate(pts)]))
            elif "circle" in ob:
                c = mapping(ob["circle"], f"{what}.circle")
                cx, cy = point(c.get("center"), f"{what}.circle.center")
                self.circles.append((f"obstacle {i} (circle)", cx, cy,
                                     number(c.get("radius"), f"{what}.circle.radius", positive=True)))
            elif "rect" in ob:
                x0, y0, x1, y1 = rect(ob["rect"], f"{what}.rect")
                self.polygons.append((f"obstacle {i} (rect)", [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]))
            else:
                raise InputError(f"{what}: an obstacle has one of polygon, circle or rect")
        self.map_spec = None
        if world.get("map") is not None:
            m = mapping(world["map"], "world.map")
            if "image" not in m or not isinstance(m["image"], str):
                raise InputError("world.map.image: expected the path of a PNG image")
            image = os.path.join(os.path.dirname(path), m["image"])
            size = point(m.get("size"), "world.map.size")
            if size[0] <= 0 or size[1] <= 0:
                raise InputError("world.map.size: both sides must be > 0")
            origin = point(m["origin"], "world.map.origin") if "origin" in m else (0.0, 0.0)
            self.map_spec = (image, origin, size)
        robots = doc.get("robots")
        if not isinstance(robots, list) or not robots:
            raise InputError("robots: expected a non-empty list")
        self.robots = []  # by id: dict(name, goal, pose | region + yaw, model)
        for i, item in enumerate(robots):
            what = f"robots.{i}"
            item = mapping(item, what)
            goal = goal_of(item.get("goal"), f"{what}.goal") or self.goal
            model = str(item.get("model", "x80"))
            if "count" in item:
                count = item["count"]
                if isinstance(count, bool) or not isinstance(count, int) or count < 1:
                    raise InputError(f"{what}.count: expected a whole number >= 1")
                region = rect(item.get("region"), f"{what}.region")
                yaw = item.get("yaw")
                yaw = None if yaw is None or yaw == "random" else wrap(number(yaw, f"{what}.yaw") * (math.pi / 180.0))
                for k in range(count):
                    self.robots.append({"name": self._name(item, k + 1), "goal": goal, "pose": None,
                                        "region": region, "yaw": yaw, "model": model})
            else:
                pose = item.get("pose")
                if not isinstance(pose, list) or len(pose) != 3:
                    raise InputError(f"{what}.pose: expected [x, y, yaw_deg]")
                x, y, yaw = (number(v, f"{what}.pose.{k}") for k, v in enumerate(pose))
                self.robots.append({"name": self._name(item, ""), "goal": goal,
                                    "pose": (x, y, wrap(yaw * (math.pi / 180.0))), "region": None, "yaw": None,
                                    "model": model})

    @staticmethod
    def _name(item, suffix):
        """The robot's name as given (a group's members numbered), None when
        not given, False when YAML read it as something else than text."""
        name = item.get("name")
        if name is None:
            return None
        return f"{name}{suffix}" if isinstance(name, str) else False

    def make_world(self):
        occmap = None
        if self.map_spec:
            image, origin, size = self.map_spec
            cols, rows, occ = load_png_occupancy(image)
            occmap = OccupancyMap(cols, rows, occ, origin, size)
        return World(self.polygons, self.circles, self.bounds, occmap)


def load_metrics(path):
    try:
        with open(path, encoding="utf-8") as f:
            m = json.load(f)
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from None
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(f"{path} is not valid JSON: {e}") from None
    if not isinstance(m, dict):
        raise InputError(f"{path}: expected a JSON object")

    def need(obj, key, where):
        if key not in obj:
            raise InputError(f"metrics.json: {where}has no '{key}'")
        return obj[key]

    def whole(obj, key, where=""):
        v = need(obj, key, where)
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise InputError(f"metrics.json: {where}{key} is {v!r}, not a whole number")
        return v

    def num(obj, key, where="", nullable=False):
        v = need(obj, key, where)
        if v is None and nullable:
            return None
        return number(v, f"metrics.json: {where}{key}")

    def flag(obj, key, where=""):
        v = need(obj, key, where)
        if not isinstance(v, bool):
            raise InputError(f"metrics.json: {where}{key} is {v!r}, not true or false")
        return v

    out = {
        "dt": num(m, "dt"), "steps": whole(m, "steps"), "sim_time": num(m, "sim_time"),
        "stop_reason": need(m, "stop_reason", ""), "all_arrived": flag(m, "all_arrived"),
        "arrived_count": whole(m, "arrived_count"), "obstacle_collisions": whole(m, "obstacle_collisions"),
        "robot_collisions": whole(m, "robot_collisions"),
        "min_obstacle_clearance": num(m, "min_obstacle_clearance", nullable=True),
        "min_robot_separation": num(m, "min_robot_separation", nullable=True),
        "backend": m.get("backend"), "formation": m.get("formation"),
        "run_id": m.get("run_id"),
        "trajectory_bytes": m.get("trajectory_bytes"), "trajectory_crc32": m.get("trajectory_crc32"),
    }
    if "complete" in m and m["complete"] is not True:
        raise InputError(f"metrics.json: complete is {m['complete']!r}, not true: the run did not finish")
    if out["dt"] <= 0:
        raise InputError(f"metrics.json: dt is {out['dt']}")
    robots = need(m, "robots", "")
    if not isinstance(robots, list):
        raise InputError("metrics.json: robots is not a list")
    out["robots"] = []
    for i, r in enumerate(robots):
        where = f"robots[{i}]."
        if not isinstance(r, dict):
            raise InputError(f"metrics.json: robots[{i}] is not an object")
        rid = whole(r, "id", where)
        if rid != i:
            raise InputError(f"metrics.json: robots[{i}] has id {rid}")
        rb = {"id": rid, "name": str(need(r, "name", where)), "role": str(r.get("role", "")),
              "radius": num(r, "radius", where), "v_max": num(r, "v_max", where),
              "omega_max": num(r, "omega_max", where), "arrived": flag(r, "arrived", where),
              "arrival_time": num(r, "arrival_time", where, nullable=True),
              "path_length": num(r, "path_length", where),
              "obstacle_collisions": whole(r, "obstacle_collisions", where),
              "robot_collisions": whole(r, "robot_collisions", where)}
        for key in ("drive_v_max", "drive_omega_max"):
            rb[key] = num(r, key, where) if key in r else None
        fp = need(r, "final_pose", where)
        if not isinstance(fp, list) or len(fp) != 3:
            raise InputError(f"metrics.json: {where}final_pose is {fp!r}, not [x, y, theta]")
        rb["final_pose"] = tuple(number(v, f"metrics.json: {where}final_pose") for v in fp)
        if rb["radius"] <= 0:
            raise InputError(f"metrics.json: {where}radius is {rb['radius']}")
        out["robots"].append(rb)
    return out


class Trajectory:
    """trajectory.csv as flat arrays, index k * n + id for the k-th
    recorded time."""

    def __init__(self, path, n, dt):
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError as e:
            raise InputError(f"cannot read {path}: {e.strerror}") from None
        self.bytes, self.crc32 = len(data), zlib.crc32(data)
        try:
            text = data.decode("ascii")
        except UnicodeDecodeError as e:
            raise InputError(f"trajectory.csv: byte {e.start} is not text") from None
        if not text:
            raise InputError("trajectory.csv is empty")
        lines = text.split("\n")
        if lines[-1] != "":
            raise InputError(f"trajectory.csv:{len(lines)}: the last line is cut short (no newline at the end)")
        lines.pop()
        # Comment lines before the header: the run id, "# run_id: ID".
        self.comments = 0
        self.run_id = None
        while self.comments < len(lines) and lines[self.comments].startswith("#"):
            line = lines[self.comments].rstrip("\r")
            if line.startswith(RUN_ID_PREFIX):
                self.run_id = line[len(RUN_ID_PREFIX):]
            self.comments += 1
        lines = lines[self.comments:]
        if not lines:
            raise InputError("trajectory.csv has no header")
        head = lines[0].rstrip("\r").split(",")
        if head[:7] != HEADER:
            raise InputError(f"trajectory.csv:{1 + self.comments}: the header is {','.join(head)!r}, "
                             f"not {','.join(HEADER)!r}")
        width = len(head)
        rows = len(lines) - 1
        if rows == 0:
            raise InputError("trajectory.csv has no rows")
        self.n = n
        if not self._read_fast(lines, width, n):
            self._read_checked(lines, width, n)
        self.ticks = [round(t / dt) for t in self.times]

    def _read_fast(self, lines, width, n):
        """Whole columns at once; False when anything is amiss, for
        _read_checked to find and name."""
        body = lines[1:]
        if any(line.count(",") != width - 1 for line in body):
            return False
        flat = ",".join(body).split(",")
        try:
            t = list(map(float, flat[0::width]))
            ids = list(map(int, flat[1::width]))
            cols = [array("d", map(float, flat[k::width])) for k in range(2, 7)]
        except ValueError:
            return False
        rows = len(body)
        if rows % n or ids != list(range(n)) * (rows // n):
            return False
        if not all(map(math.isfinite, t)) or not all(all(map(math.isfinite, c)) for c in cols):
            return False
        times = t[0::n]
        if any(t[k * n:(k + 1) * n].count(times[k]) != n for k in range(len(times))):
            return False
        if any(not b > a for a, b in zip(times, times[1:])):
            return False
        self.times = times
        self.X, self.Y, self.TH, self.V, self.W = cols
        return True

    def _read_checked(self, lines, width, n):
        """Row by row, raising InputError at the first row that is amiss."""
        rows = len(lines) - 1
        self.times = []
        X, Y, TH, V, W = (array("d") for _ in range(5))
        names = HEADER[2:]
        t_now = None
        for j in range(rows):
            lineno = j + 2 + self.comments
            parts = lines[j + 1].rstrip("\r").split(",")
            if len(parts) != width:
                raise InputError(f"trajectory.csv:{lineno}: {len(parts)} fields, not {width}")
            try:
                t = float(parts[0])
                rid = int(parts[1])
                vals = [float(p) for p in parts[2:7]]
            except ValueError:
                bad = next(p for k, p in enumerate(parts[:7]) if not _parses(p, int if k == 1 else float))
                what = "a robot id" if bad == parts[1] and not _parses(bad, int) else "a number"
                raise InputError(f"trajectory.csv:{lineno}: {bad!r} is not {what}") from None
            if not math.isfinite(t):
                raise InputError(f"trajectory.csv:{lineno}: t is {parts[0]}")
            for name, v in zip(names, vals):
                if not math.isfinite(v):
                    raise InputError(f"trajectory.csv:{lineno}: {name} is {v} for robot {rid} at t={t:g}")
            want = j % n
            if want == 0:
                if t_now is not None and not t > t_now:
                    raise InputError(f"trajectory.csv:{lineno}: t={t:g} does not come after t={t_now:g}")
                t_now = t
                self.times.append(t)
            elif t != t_now:
                raise InputError(f"trajectory.csv:{lineno}: t={t:g} among the rows of t={t_now:g} "
                                 f"(robot {want} expected: a row per robot at every time, by id)")
            if rid != want:
                raise InputError(f"trajectory.csv:{lineno}: robot {rid} where robot {want} was expected at "
                                 f"t={t:g} (a row per robot at every time, by id)")
            X.append(vals[0])
            Y.append(vals[1])
            TH.append(vals[2])
            V.append(vals[3])
            W.append(vals[4])
        if rows % n:
            raise InputError(f"trajectory.csv ends after {rows % n} of {n} robots' rows at t={t_now:g} "
                             f"(cut short?)")
        self.X, self.Y, self.TH, self.V, self.W = X, Y, TH, V, W


def scenario_run_id(path):
    """The run id in the scenario's first line ("# run_id: ID"), or None."""
    try:
        with open(path, "rb") as f:
            first = f.readline().decode("utf-8", "replace").rstrip("\r\n")
    except OSError:
        return None
    return first[len(RUN_ID_PREFIX):] if first.startswith(RUN_ID_PREFIX) else None


def check_one_run(met, traj, scenario_id, scn_path):
    """Files of two runs in one directory cannot be checked against each other."""
    metrics_id = met["run_id"]
    if metrics_id is None:
        return  # written before runs had ids
    named_crc, named_bytes = met["trajectory_crc32"], met["trajectory_bytes"]
    if named_crc is None:
        raise InputError(f"metrics.json of run {metrics_id} names no trajectory.csv (a run with --no-trajectory), "
                         f"but one is there: files of different runs")
    if named_crc != f"0x{traj.crc32:08x}" or named_bytes != traj.bytes:
        raise InputError(f"trajectory.csv ({traj.bytes} bytes, CRC-32 0x{traj.crc32:08x}) is not the one metrics.json "
                         f"of run {metrics_id} names ({named_bytes} bytes, CRC-32 {named_crc}): files of different runs")
    if scenario_id is not None and scenario_id != metrics_id:
        raise InputError(f"metrics.json is of run {metrics_id} but {os.path.basename(scn_path)} of run "
                         f"{scenario_id}: files of different runs")


def _parses(s, kind):
    try:
        kind(s)
        return True
    except ValueError:
        return False


# --- The checks ----------------------------------------------------------------

class Failures:
    def __init__(self):
        self.items = []
        self.count = 0

    def add(self, kind, t, msg):
        self.count += 1
        if len(self.items) < 5000:
            self.items.append((kind, t if t is not None else math.inf, self.count, msg))

    def sorted(self):
        return sorted(self.items)


def fmt_t(t):
    return f"t={t:.10g} s"


def check(scn_path, run_dir):
    """Returns (failures, summary words, notes)."""
    notes = []
    fails = Failures()
    scn = Scenario(scn_path)
    met = load_metrics(os.path.join(run_dir, "metrics.json"))
    world = scn.make_world()
    n = len(met["robots"])
    if len(scn.robots) != n:
        fails.add(RECORD, None, f"the scenario has {len(scn.robots)} robots, metrics.json {n}")
        return fails, "", notes
    dt = met["dt"]
    if abs(dt - scn.dt) > 1e-12 * max(1.0, scn.dt):
        fails.add(RECORD, None, f"metrics.json dt {dt} but the scenario's sim.dt is {scn.dt}")
    traj = Trajectory(os.path.join(run_dir, "trajectory.csv"), n, dt)
    check_one_run(met, traj, scenario_run_id(scn_path), scn_path)
    robots = met["robots"]
    times, ticks = traj.times, traj.ticks
    K = len(times)
    X, Y, TH, V, W = traj.X, traj.Y, traj.TH, traj.V, traj.W
    steps = met["steps"]

    # --- The record: times on the step grid, every K-th step, the last at the end.
    for t, k in zip(times, ticks):
        if abs(t - k * dt) > EPS_TIME_REL * max(1.0, abs(t)):
            fails.add(RECORD, t, f"row time {fmt_t(t)} is not a whole number of steps of dt={dt:g}")
            break
    every = ticks[1] - ticks[0] if K >= 3 else max(1, steps)
    if ticks[0] != 0:
        fails.add(RECORD, times[0], f"the first rows are at {fmt_t(times[0])}, not t=0")
    if abs(met["sim_time"] - steps * dt) > EPS_TIME_REL * max(1.0, met["sim_time"]):
        fails.add(RECORD, None, f"sim_time {met['sim_time']} is not steps x dt = {steps} x {dt}")
    if ticks[-1] != steps:
        fails.add(RECORD, times[-1], f"the last rows are at {fmt_t(times[-1])} but metrics.json has {steps} steps "
                                     f"(t={steps * dt:.10g} s)")
    elif K == 1 and steps != 0:
        fails.add(RECORD, None, f"trajectory.csv has one time, metrics.json {steps} steps")
    elif K >= 2:
        # Rows after every K-th step from the first, and after the last.
        want = list(range(0, steps, every)) + [steps] if every >= 1 else []
        if ticks != want:
            bad = next((i for i, (a, b) in enumerate(zip(ticks, want)) if a != b), min(len(ticks), len(want)))
            bad = min(bad, K - 1)
            fails.add(RECORD, times[bad], f"rows are not at every {every} steps and the last: step {ticks[bad]} at "
                                          f"{fmt_t(times[bad])} is out of place")
    exact = all(b - a == 1 for a, b in zip(ticks, ticks[1:]))
    gap_max = max((b - a for a, b in zip(ticks, ticks[1:])), default=1) * dt
    if not exact:
        notes.append(f"rows every {every} steps: per-step motion checked only where rows are one dt apart, "
                     f"metrics within the bounds the gaps leave")

    # --- Who the robots are.
    vlims, wlims = [], []
    for i, (rb, decl) in enumerate(zip(robots, scn.robots)):
        vl = rb["drive_v_max"] if rb["drive_v_max"] is not None else rb["v_max"]
        wl = rb["drive_omega_max"] if rb["drive_omega_max"] is not None else rb["omega_max"]
        vlims.append(vl)
        wlims.append(wl)
        want_name = f"robot{i + 1}" if decl["name"] is None else decl["name"]
        if want_name is not False and rb["name"] != want_name:
            fails.add(RECORD, None, f"robot {i} is named {rb['name']!r} in metrics.json, {want_name!r} in the scenario")
        want_r = MODEL_RADIUS.get(decl["model"])
        if want_r is not None and abs(rb["radius"] - want_r) > 1e-12:
            fails.add(RECORD, None, f"robot {i} ({rb['name']}) has radius {rb['radius']} but an {decl['model']} "
                                    f"is {want_r} m")
        x, y, th = X[i], Y[i], TH[i]
        if decl["pose"] is not None:
            px, py, pth = decl["pose"]
            if math.hypot(x - px, y - py) > EPS_METRIC or abs(wrap(th - pth)) > EPS_TURN:
                fails.add(RECORD, 0.0, f"robot {i} ({rb['name']}) starts at ({x:.6g}, {y:.6g}, {th:.6g} rad), "
                                       f"not at the scenario's pose ({px:g}, {py:g}, {pth:.6g} rad)")
        else:
            rx0, ry0, rx1, ry1 = decl["region"]
            if not (rx0 <= x <= rx1 and ry0 <= y <= ry1):
                fails.add(RECORD, 0.0, f"robot {i} ({rb['name']}) starts at ({x:.6g}, {y:.6g}), outside its "
                                       f"group's region")
            if decl["yaw"] is not None and abs(wrap(th - decl["yaw"])) > EPS_TURN:
                fails.add(RECORD, 0.0, f"robot {i} ({rb['name']}) starts heading {th:.6g} rad, not its group's yaw")
    radii = [rb["radius"] for rb in robots]
    names = [rb["name"] for rb in robots]

    def who(i):
        return f"robot {i} ({names[i]})"

    # --- Footprints against the static world; the least clearance.
    best_clear = math.inf
    if world.has_geometry:
        sd = world.signed_distance
        for k in range(K):
            t = times[k]
            base = k * n
            for i in range(n):
                x, y, r = X[base + i], Y[base + i], radii[i]
                cap = (best_clear if best_clear > 0.0 else 0.0) + r + 1e-9
                c = sd(x, y, cap) - r
                if c < best_clear:
                    best_clear = c
                if c < -EPS_OVERLAP:
                    # What it overlaps, for the first ones (the search is slow).
                    depth, what = world.describe(x, y, r) if fails.count < 200 else (-c, "the static world")
                    fails.add(OVERLAP, t, f"{who(i)} overlaps {what} by {depth:.4f} m at {fmt_t(t)}, "
                                          f"at ({x:.4f}, {y:.4f})")

    # --- Footprints against each other, on a grid per time; the least separation.
    best_sep = math.inf
    rmax = max(radii)
    if n >= 2:
        for k in range(K):
            t = times[k]
            base = k * n
            first = best_sep == math.inf
            h = (best_sep if best_sep > 0.0 else 0.0) + 2.0 * rmax + 1e-9 if not first else 2.0 * rmax + 1.0
            while True:
                found = _pairs(X, Y, base, n, radii, h, t, fails, who)
                if found < best_sep:
                    best_sep = found
                if not first or best_sep + 2.0 * rmax <= h:
                    break
                h *= 2.0

    # --- Each robot's motion, path and arrival.
    backend = met["backend"]
    lat_abs, lat_rel = (LATERAL_ABS_SIM, LATERAL_REL_SIM) if backend == "sim" else (LATERAL_ABS, LATERAL_REL)
    path_lengths = [0.0] * n
    path_bounds = [0.0] * n
    for i in range(n):
        rb = robots[i]
        vl, wl, r = vlims[i], wlims[i], radii[i]
        path = 0.0
        bound = 0.0
        for k in range(K):
            j = k * n + i
            t = times[k]
            v, w = V[j], W[j]
            if abs(v) > vl * (1 + EPS_LIMIT_REL) or abs(w) > wl * (1 + EPS_LIMIT_REL):
                fails.add(LIMIT, t, f"{who(i)} command v={v:.6g} m/s, omega={w:.6g} rad/s at {fmt_t(t)} exceeds its "
                                    f"drive limits {vl:g} m/s, {wl:g} rad/s")
            if k + 1 == K:
                break
            j1 = j + n
            x0, y0, th0 = X[j], Y[j], TH[j]
            x1, y1, th1 = X[j1], Y[j1], TH[j1]
            gap_steps = ticks[k + 1] - ticks[k]
            gap = gap_steps * dt
            dx, dy = x1 - x0, y1 - y0
            d = math.hypot(dx, dy)
            path += d
            # The path is summed step by step: within a gap of several steps
            # it is at least the chord and at most what the limit allows.
            bound += d if gap_steps == 1 else vl * gap
            dth = wrap(th1 - th0)
            if d > vl * gap * (1 + EPS_LIMIT_REL) + 1e-12:
                fails.add(LIMIT, t, f"{who(i)} moved {d:.6g} m in {gap:g} s from {fmt_t(t)}, faster than its drive "
                                    f"limit {vl:g} m/s allows, from ({x0:.4f}, {y0:.4f}) to ({x1:.4f}, {y1:.4f})")
            if wl * gap < math.pi and abs(dth) > wl * gap * (1 + EPS_LIMIT_REL) + 1e-12:
                fails.add(LIMIT, t, f"{who(i)} turned {dth:.6g} rad in {gap:g} s from {fmt_t(t)}, faster than its "
                                    f"drive limit {wl:g} rad/s allows")
            # A long step could pass through a thin wall between clear ends.
            if world.has_geometry and d > 0.5 * r and world.signed_distance(x0, y0, r) - r >= -EPS_OVERLAP and \
                    world.signed_distance(x1, y1, r) - r >= -EPS_OVERLAP:
                pieces = math.ceil(d / (0.5 * r))
                for p in range(1, pieces):
                    f = p / pieces
                    px, py = x0 + dx * f, y0 + dy * f
                    if world.signed_distance(px, py, r) - r < -EPS_OVERLAP:
                        depth, what = world.describe(px, py, r)
                        fails.add(SWEEP, t, f"{who(i)} passes through {what} (by {depth:.4f} m) between "
                                              f"{fmt_t(t)} and t={times[k + 1]:.10g} s, at ({px:.4f}, {py:.4f})")
                        break
            if gap_steps != 1:
                continue
            # One step: an arc of the row's command, along the mean heading.
            mid = th0 + 0.5 * dth
            ux, uy = math.cos(mid), math.sin(mid)
            along = dx * ux + dy * uy
            lateral = abs(dy * ux - dx * uy)
            if lateral > lat_abs + lat_rel * d:
                fails.add(MOTION, t, f"{who(i)} moved sideways: {lateral:.4f} m across its heading in a {d:.4f} m "
                                     f"step at {fmt_t(t)}, at ({x0:.4f}, {y0:.4f})")
            if abs(wrap(dth - w * dt)) > EPS_TURN:
                fails.add(MOTION, t, f"{who(i)} turned {dth:.6g} rad in the step at {fmt_t(t)}, but its command "
                                     f"omega={w:.6g} rad/s turns {w * dt:.6g} rad")
            chord = abs(v) * dt * sinc(0.5 * w * dt)
            if abs(d - chord) > EPS_CHORD + EPS_CHORD * chord:
                fails.add(MOTION, t, f"{who(i)} moved {d:.6g} m in the step at {fmt_t(t)}, but its command "
                                     f"v={v:.6g} m/s, omega={w:.6g} rad/s moves {chord:.6g} m")
            elif d > EPS_CHORD and along * v < 0.0:
                fails.add(MOTION, t, f"{who(i)} moved {'backward' if along < 0 else 'forward'} in the step at "
                                     f"{fmt_t(t)} against its command v={v:.6g} m/s")
        path_lengths[i] = path
        path_bounds[i] = bound

        # Arrival: the first time within tolerance of its goal, the simulator's test.
        goal = scn.robots[i]["goal"]
        arrived, at = rb["arrived"], rb["arrival_time"]
        if goal is None:
            if arrived or at is not None:
                fails.add(METRIC, at, f"{who(i)} is reported arrived but has no goal")
            continue
        if arrived and at is None:
            fails.add(METRIC, None, f"{who(i)} is reported arrived with no arrival_time")
            continue
        if not arrived and at is not None:
            fails.add(METRIC, at, f"{who(i)} has arrival_time {at:g} but is reported not arrived")
            continue
        _check_arrival(i, goal, arrived, at, traj, dt, steps, exact, vl, fails, who)

    # --- The metrics against what the rows give.
    tol_gap_clear = 0.0 if exact else max(vlims) * gap_max / 2.0
    tol_gap_sep = 0.0 if exact else max(vlims) * gap_max
    rep = met["min_obstacle_clearance"]
    mine = best_clear if best_clear < math.inf else None
    if mine is None and rep is not None:
        fails.add(METRIC, None, f"min_obstacle_clearance is {rep:g} but there is no obstacle or wall to measure")
    elif mine is not None and rep is None:
        fails.add(METRIC, None, f"min_obstacle_clearance is null but the trajectory gives {mine:.6f} m")
    elif mine is not None and not (mine - tol_gap_clear - EPS_METRIC <= rep <= mine + EPS_METRIC):
        fails.add(METRIC, None, f"min_obstacle_clearance is {rep:.6f} m but the trajectory gives {mine:.6f} m"
                  + ("" if exact else f" (at most {tol_gap_clear:.4f} m less between rows)"))
    rep = met["min_robot_separation"]
    mine = best_sep if n >= 2 else None
    if mine is None and rep is not None:
        fails.add(METRIC, None, f"min_robot_separation is {rep:g} with only one robot")
    elif mine is not None and rep is None:
        fails.add(METRIC, None, f"min_robot_separation is null but the trajectory gives {mine:.6f} m")
    elif mine is not None and not (mine - tol_gap_sep - EPS_METRIC <= rep <= mine + EPS_METRIC):
        fails.add(METRIC, None, f"min_robot_separation is {rep:.6f} m but the trajectory gives {mine:.6f} m"
                  + ("" if exact else f" (at most {tol_gap_sep:.4f} m less between rows)"))
    for i, rb in enumerate(robots):
        rep = rb["path_length"]
        mine = path_lengths[i]
        slack = EPS_METRIC + 1e-9 * mine
        if exact and abs(rep - mine) > slack:
            fails.add(METRIC, None, f"{who(i)} path_length is {rep:.6f} m but the trajectory gives {mine:.6f} m")
        elif not exact and not (mine - slack <= rep <= path_bounds[i] + slack):
            fails.add(METRIC, None, f"{who(i)} path_length is {rep:.6f} m but the rows give {mine:.6f} m "
                                    f"(at most {path_bounds[i]:.6f} m with the steps between them)")
        last = (K - 1) * n + i
        fx, fy, fth = rb["final_pose"]
        if math.hypot(fx - X[last], fy - Y[last]) > EPS_METRIC or abs(wrap(fth - TH[last])) > EPS_TURN:
            fails.add(METRIC, times[-1], f"{who(i)} final_pose ({fx:.6g}, {fy:.6g}, {fth:.6g}) is not its last row "
                                         f"({X[last]:.6g}, {Y[last]:.6g}, {TH[last]:.6g})")
    arrived = [rb["arrived"] for rb in robots]
    n_arrived = sum(arrived)
    if met["arrived_count"] != n_arrived:
        fails.add(METRIC, None, f"arrived_count is {met['arrived_count']} but {n_arrived} robots are reported arrived")
    with_goal = sum(1 for d in scn.robots if d["goal"] is not None)
    all_arrived = with_goal > 0 and n_arrived == with_goal
    if met["all_arrived"] != all_arrived:
        fails.add(METRIC, None, f"all_arrived is {str(met['all_arrived']).lower()} but {n_arrived} of the "
                                f"{with_goal} robots with a goal arrived")
    for key in ("obstacle_collisions", "robot_collisions"):
        total = sum(rb[key] for rb in robots)
        if met[key] != total:
            fails.add(METRIC, None, f"{key} is {met[key]} but the robots' own add up to {total}")
    _check_stop(scn, met, robots, fails)
    sep_words = "n/a" if n < 2 else f"{best_sep:.4f} m"
    clear_words = "n/a" if best_clear == math.inf else f"{best_clear:.4f} m"
    map_words = ""
    if world.map is not None:
        map_words = f", map {world.map.cols}x{world.map.rows} cells ({world.map.occupied_count} occupied)"
    summary = (f"{n} robots, {K} times x {n} rows (every {every if not exact else 1} step{'s' if not exact else ''}), "
               f"min clearance {clear_words}, min separation {sep_words}, arrived {n_arrived}/{n}{map_words}")
    return fails, summary, notes


def _check_arrival(i, goal, arrived, at, traj, dt, steps, exact, vl, fails, who):
    """arrived and arrival_time against the first row within tolerance."""
    gx, gy, tol = goal
    n, X, Y, times, ticks = traj.n, traj.X, traj.Y, traj.times, traj.ticks
    first_in = None
    for k in range(len(times)):
        j = k * n + i
        dist = math.hypot(X[j] - gx, Y[j] - gy)
        if arrived and times[k] >= at - EPS_TIME_REL * max(1.0, at):
            break
        if dist <= tol - EPS_GOAL:
            if arrived:
                fails.add(METRIC, times[k], f"{who(i)} came within {tol:g} m of its goal at {fmt_t(times[k])}, "
                                            f"before its arrival_time {at:g} s")
            else:
                fails.add(METRIC, times[k], f"{who(i)} came within {tol:g} m of its goal at {fmt_t(times[k])} "
                                            f"({dist:.4f} m, at ({X[j]:.4f}, {Y[j]:.4f})) but is reported "
                                            f"not arrived")
            return
    if not arrived:
        return
    for k in range(len(times)):
        j = k * n + i
        if math.hypot(X[j] - gx, Y[j] - gy) <= tol + EPS_GOAL:
            first_in = k
            break
    if first_in is None and exact:
        fails.add(METRIC, at, f"{who(i)} is reported arrived at t={at:g} s but never came within {tol:g} m of its "
                              f"goal ({gx:g}, {gy:g})")
        return
    at_tick = round(at / dt)
    if abs(at - at_tick * dt) > EPS_TIME_REL * max(1.0, at) or not 0 <= at_tick <= steps:
        fails.add(METRIC, at, f"{who(i)} arrival_time {at:g} is not a step of the run")
        return
    if at_tick in ticks:
        j = ticks.index(at_tick) * n + i
        dist = math.hypot(X[j] - gx, Y[j] - gy)
        if dist > tol + EPS_GOAL:
            what = "never came" if first_in is None else "was not"
            fails.add(METRIC, at, f"{who(i)} is reported arrived at t={at:g} s but {what} within {tol:g} m of "
                                  f"its goal then ({dist:.4f} m)")
        return
    # Between two recorded rows: the goal within reach from both.
    kb = next(k for k in range(len(ticks)) if ticks[k] > at_tick)
    for k, gap in ((kb - 1, at - times[kb - 1]), (kb, times[kb] - at)):
        j = k * n + i
        dist = math.hypot(X[j] - gx, Y[j] - gy)
        if dist - vl * gap > tol + EPS_GOAL:
            fails.add(METRIC, at, f"{who(i)} is reported arrived at t={at:g} s but was {dist:.4f} m from its "
                                  f"goal at {fmt_t(times[k])}, too far to have come within {tol:g} m")
            return


def _pairs(X, Y, base, n, radii, h, t, fails, who):
    """The least separation among pairs in neighbouring cells of side h at
    one time, reporting overlaps; inf when no pair shares a neighbourhood."""
    cells = {}
    for i in range(n):
        key = (math.floor(X[base + i] / h), math.floor(Y[base + i] / h))
        cell = cells.get(key)
        if cell is None:
            cells[key] = [i]
        else:
            cell.append(i)
    best = math.inf
    for (cx, cy), members in cells.items():
        for ox, oy in ((0, 0), (1, 0), (-1, 1), (0, 1), (1, 1)):
            others = members if ox == 0 and oy == 0 else cells.get((cx + ox, cy + oy))
            if not others:
                continue
            for a_pos, a in enumerate(members):
                ax, ay, ra = X[base + a], Y[base + a], radii[a]
                for b in (others[a_pos + 1:] if others is members else others):
                    s = math.hypot(ax - X[base + b], ay - Y[base + b]) - ra - radii[b]
                    if s < best:
                        best = s
                    if s < -EPS_OVERLAP:
                        lo, hi = min(a, b), max(a, b)
                        fails.add(OVERLAP, t, f"{who(lo)} overlaps {who(hi)} by {-s:.4f} m at {fmt_t(t)}, at "
                                              f"({X[base + lo]:.4f}, {Y[base + lo]:.4f}) and "
                                              f"({X[base + hi]:.4f}, {Y[base + hi]:.4f})")
    return best


def _check_stop(scn, met, robots, fails):
    """The stop_reason is one the scenario's stop condition allows, and holds."""
    reason = met["stop_reason"]
    t_end = met["sim_time"]
    times = [rb["arrival_time"] for rb in robots if rb["arrived"] and rb["arrival_time"] is not None]
    max_ticks = math.floor(scn.max_time / scn.dt + 0.5)  # std::round: halves away from zero
    leader = 0
    form = met.get("formation")
    if isinstance(form, dict) and isinstance(form.get("leader"), int) and 0 <= form["leader"] < len(robots):
        leader = form["leader"]
    else:
        roles = [i for i, rb in enumerate(robots) if rb["role"] == "leader"]
        if roles:
            leader = roles[0]

    def at_end(t):
        return t is not None and abs(t - t_end) <= EPS_TIME_REL * max(1.0, t_end)

    if reason not in (scn.stop, "max_time", "interrupted", "link_lost"):
        fails.add(METRIC, t_end, f"stop_reason is {reason!r} but the scenario stops on {scn.stop!r}")
        return
    team_in = isinstance(form, dict) and form.get("team_arrived") is True
    team_time = form.get("team_arrival_time") if isinstance(form, dict) else None
    if team_in and not robots[leader]["arrived"]:
        fails.add(METRIC, t_end, "formation.team_arrived is true but its leader did not arrive")
    met_now = {"all_arrived": met["all_arrived"], "first_arrived": met["arrived_count"] > 0,
               "leader_arrived": robots[leader]["arrived"], "team_arrived": team_in,
               "max_time": False}.get(scn.stop, False)
    if reason == "max_time":
        if met["steps"] != max_ticks:
            fails.add(METRIC, t_end, f"stop_reason is max_time after {met['steps']} steps, but max_time / dt is "
                                     f"{max_ticks} steps")
        elif met_now and scn.stop != "max_time":
            fails.add(METRIC, t_end, f"stop_reason is max_time but the run met its stop condition {scn.stop}")
    elif reason in ("interrupted", "link_lost"):
        if met["steps"] > max_ticks:
            fails.add(METRIC, t_end, f"the run went on past max_time ({met['steps']} steps)")
    else:
        if not met_now:
            fails.add(METRIC, t_end, f"stop_reason is {reason} but the condition does not hold at the end")
        elif reason == "leader_arrived":
            if not at_end(robots[leader]["arrival_time"]):
                fails.add(METRIC, t_end, f"the run stopped at t={t_end:g} s, not when its leader arrived")
        elif reason == "team_arrived":
            if not at_end(team_time if isinstance(team_time, (int, float)) else None):
                fails.add(METRIC, t_end, f"the run stopped at t={t_end:g} s, not when its team was in")
        elif reason == "first_arrived":
            if not at_end(min(times, default=None)):
                fails.add(METRIC, t_end, f"the run stopped at t={t_end:g} s, not at its first arrival")
        elif reason == "all_arrived":
            if not at_end(max(times, default=None)):
                fails.add(METRIC, t_end, f"the run stopped at t={t_end:g} s, not at its last arrival")


def one_line(text):
    """The text with control characters escaped, so a name or a chunk read
    from a file cannot break the verdict's line."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def main(argv):
    quiet = "--quiet" in argv
    args = [a for a in argv if a != "--quiet"]
    if any(a.startswith("--") for a in args) or len(args) not in (1, 2):
        print(__doc__.split("\n\n")[1])
        print("FAIL: bad usage")
        return 2
    if len(args) == 1:
        run_dir = args[0]
        scn_path = os.path.join(run_dir, "scenario.yaml")
    else:
        scn_path, run_dir = args
    if not os.path.isdir(run_dir):
        print(f"FAIL: {run_dir} is not a run directory")
        return 2
    try:
        fails, summary, notes = check(scn_path, run_dir)
    except InputError as e:
        print(f"FAIL: {one_line(str(e))}")
        return 2
    except (MemoryError, RecursionError) as e:  # pragma: no cover
        print(f"FAIL: the checker ran out of resources: {type(e).__name__}")
        return 2
    if not quiet:
        for note in notes:
            print(f"note: {one_line(note)}")
    if fails.count == 0:
        print(f"ok: {one_line(summary)}")
        return 0
    listed = fails.sorted()
    if not quiet:
        for _, _, _, msg in listed[:MAX_LISTED]:
            print(f"  {one_line(msg)}")
        if fails.count > MAX_LISTED:
            print(f"  ... and {fails.count - MAX_LISTED} more")
    more = f" (and {fails.count - 1} more failure{'s' if fails.count > 2 else ''})" if fails.count > 1 else ""
    print(f"FAIL: {one_line(listed[0][3])}{more}")
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
