#!/usr/bin/env python3
"""The layer check passes the source tree as it is and fails a copy of it
into which a forbidden include was planted: the X80 driver reaching for the
simulator, the plant interface for the sensors, the simulation for the
driver, a header of the renderer in the loop.

usage: test_check_layers.py SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SRC = None


def check(root):
    return subprocess.run([sys.executable, os.path.join(SRC, "tools", "check_layers.py"), root],
                          capture_output=True, text=True, timeout=120)


class Layers(unittest.TestCase):
    def test_the_tree_passes(self):
        p = check(SRC)
        self.assertEqual(p.returncode, 0, p.stdout)
        self.assertIn(" 0 forbidden", p.stdout)

    def test_a_planted_forbidden_include_fails(self):
        plants = [
            ("src/hardware/x80_robot.cpp", "formation/sim/simulation.hpp", "'hardware' may not include 'sim'"),
            ("include/formation/plant/plant.hpp", "sensing/range_sensing.hpp",
             "'plant' may not include 'sensing'"),
            ("src/sim/simulation.cpp", "formation/hardware/x80_plant.hpp", "'sim' may not include 'hardware'"),
            ("src/sim/simulation.cpp", "formation/render/final_image.hpp", "'sim' may not include 'render'"),
        ]
        for path, header, message in plants:
            with self.subTest(path=path, header=header), tempfile.TemporaryDirectory() as d:
                for part in ("include", "src"):
                    shutil.copytree(os.path.join(SRC, part), os.path.join(d, part))
                with open(os.path.join(d, path), "a") as f:
                    f.write(f'\n#include "{header}"\n')
                p = check(d)
                self.assertEqual(p.returncode, 1, p.stdout)
                self.assertIn(path, p.stdout)
                self.assertIn(message, p.stdout)
                self.assertIn(" 1 forbidden", p.stdout)


if __name__ == "__main__":
    SRC = os.path.abspath(sys.argv[1])
    unittest.main(argv=[sys.argv[0], "-v"])
