#!/usr/bin/env python3
"""Pictures, animations and redraws through the CLI, as a user makes them.

usage: test_pictures.py FORMATION_CLI SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.dom.minidom

CLI = SRC = None


def formation(*args, env=None):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600, env=env)


def gif_frames(path):
    """Every frame of an animated GIF as RGB triples, decoded here (the
    standard library has no GIF reader): [[(r, g, b), ...], ...]. Only what
    the project writes: full frames on one global palette, no interlace."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:6] in (b"GIF87a", b"GIF89a"), path
    width, height, flags = int.from_bytes(data[6:8], "little"), int.from_bytes(data[8:10], "little"), data[10]
    assert flags & 0x80, "a global palette"
    n = 2 << (flags & 7)
    palette = [tuple(data[13 + 3 * i:16 + 3 * i]) for i in range(n)]
    pos = 13 + 3 * n

    def sub_blocks(at):
        out = bytearray()
        while data[at]:
            out += data[at + 1:at + 1 + data[at]]
            at += 1 + data[at]
        return bytes(out), at + 1

    frames = []
    while data[pos] != 0x3B:  # the trailer
        if data[pos] == 0x21:  # an extension (graphic control, loop): skipped
            _, pos = sub_blocks(pos + 2)
            continue
        assert data[pos] == 0x2C, f"an image descriptor at {pos}"
        w, h = int.from_bytes(data[pos + 5:pos + 7], "little"), int.from_bytes(data[pos + 7:pos + 9], "little")
        assert (w, h) == (width, height) and not data[pos + 9] & 0xC0, "full frames, no local palette, no interlace"
        min_size = data[pos + 10]
        stream, pos = sub_blocks(pos + 11)
        frames.append([palette[i] for i in lzw_decode(stream, min_size, w * h)])
    return frames


def lzw_decode(stream, min_size, count):
    """GIF's variable-width LZW: `count` palette indices from `stream`."""
    clear, end = 1 << min_size, (1 << min_size) + 1
    table = [bytes([i]) for i in range(clear)] + [b"", b""]
    size, prev, out = min_size + 1, None, bytearray()
    bits, nbits, at = int.from_bytes(stream, "little"), len(stream) * 8, 0
    while at + size <= nbits:
        code = (bits >> at) & ((1 << size) - 1)
        at += size
        if code == clear:
            table, size, prev = table[:clear + 2], min_size + 1, None
            continue
        if code == end:
            break
        if code < len(table):
            entry = table[code]
            if prev is not None:
                table.append(prev + entry[:1])
        else:  # the code being defined: the previous entry and its own first byte
            entry = prev + prev[:1]
            table.append(entry)
        out += entry
        prev = entry
        if len(table) == 1 << size and size < 12:
            size += 1
    assert len(out) >= count, (len(out), count)
    return out[:count]


def hit_red(pixel):
    """The red of the beams' hit points (nothing else in ch8-one-obstacle is that red)."""
    r, g, b = pixel
    return r >= 200 and g <= 60 and b <= 60


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


class Pictures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.run_dir = os.path.join(cls.tmp, "run")
        p = formation("run", "thesis/ch8-one-obstacle", "--out", cls.run_dir, "--snapshots", "10", "--gif",
                      "--width", "600")
        assert p.returncode == 0, p.stderr
        cls.stdout = p.stdout

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_run_directory_is_self_contained(self):
        for name in ("metrics.json", "trajectory.csv", "final.png", "scenario.yaml"):
            self.assertTrue(os.path.exists(os.path.join(self.run_dir, name)), name)
        p = formation("validate", os.path.join(self.run_dir, "scenario.yaml"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("'thesis/ch8-one-obstacle'", p.stdout)

    def test_snapshots_every_s_seconds_named_by_time(self):
        snaps = sorted(f for f in os.listdir(self.run_dir) if f.startswith("snap-"))
        # The run lasts 31 s: pictures at 0, 10, 20 and 30 s.
        self.assertEqual(snaps, ["snap-0000.0s.png", "snap-0010.0s.png", "snap-0020.0s.png", "snap-0030.0s.png"])
        w, _ = png_size(os.path.join(self.run_dir, snaps[0]))
        self.assertEqual(w, 600)

    def test_gif_is_an_animation(self):
        with open(os.path.join(self.run_dir, "run.gif"), "rb") as f:
            data = f.read()
        self.assertEqual(data[:6], b"GIF89a")
        self.assertIn(b"NETSCAPE2.0", data)
        self.assertGreater(data.count(b"\x21\xf9\x04"), 20)  # graphic control blocks: one per frame

    def test_gif_layers_leave_the_beams_out_when_not_asked_for(self):
        # Two seconds beside the hexagon, where the sonars read it: the hit points are red.
        counts = {}
        for name, layers in (("no-beams", ["--layers", "trails,goals"]), ("beams", ["--layers", "trails,goals,beams"]),
                             ("default", [])):
            out = os.path.join(self.tmp, "gif-" + name)
            p = formation("render", self.run_dir, "--out", out, "--gif", "--from", "10", "--to", "12", "--width",
                          "400", "--quiet", *layers)
            self.assertEqual(p.returncode, 0, p.stderr)
            frames = gif_frames(os.path.join(out, "run.gif"))
            self.assertGreater(len(frames), 10)
            counts[name] = [sum(map(hit_red, f)) for f in frames]
        self.assertEqual(max(counts["no-beams"]), 0, "no beam drawn in any frame")
        self.assertGreater(min(counts["beams"]), 0, "beams drawn in every frame")
        self.assertGreater(min(counts["default"]), 0, "beams by default in animations of a few robots")

    def test_render_reproduces_final_png(self):
        out = os.path.join(self.tmp, "again")
        p = formation("render", self.run_dir, "--out", out, "--width", "600")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(self.run_dir, "final.png"), "rb") as a, open(os.path.join(out, "final.png"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_render_svg_and_pdf_with_layers_and_a_window(self):
        out = os.path.join(self.tmp, "vector")
        p = formation("render", self.run_dir, "--out", out, "--format", "svg", "--layers", "all", "--from", "5",
                      "--to", "15")
        self.assertEqual(p.returncode, 0, p.stderr)
        doc = xml.dom.minidom.parse(os.path.join(out, "final.svg"))  # raises if not well-formed
        self.assertEqual(doc.documentElement.tagName, "svg")
        p = formation("render", self.run_dir, "--out", out, "--format", "pdf")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "final.pdf"), "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")

    def test_render_rejects_what_is_not_a_run(self):
        p = formation("render", self.tmp)
        self.assertEqual(p.returncode, 2)
        self.assertIn("not a run directory", p.stderr)
        p = formation("render", self.run_dir, "--layers", "trails,wings")
        self.assertEqual(p.returncode, 2)
        self.assertIn("wings", p.stderr)

    def test_video_through_ffmpeg_or_a_clear_message(self):
        out = os.path.join(self.tmp, "video")
        env = dict(os.environ)
        if shutil.which("ffmpeg"):
            p = formation("render", self.run_dir, "--out", out, "--video", "--video-speed", "4")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(out, "run.mp4"), "rb") as f:
                self.assertEqual(f.read(12)[4:8], b"ftyp")
        env["PATH"] = "/nonexistent"
        p = formation("render", self.run_dir, "--out", out + "-none", "--video", env=env)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"ffmpeg is not installed")


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0], "-v"])
