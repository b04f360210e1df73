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
