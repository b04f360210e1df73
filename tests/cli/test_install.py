#!/usr/bin/env python3
"""An installed or moved CLI finds its bundled scenarios, and a user's
folder given by FORMATION_SCENARIOS takes their place; no path of the
build machine is baked in. A program of one's own (examples/cpp) builds
against the installed CMake package and against the source tree added as
a subdirectory, and runs its own controller in the library's loop.

usage: test_install.py FORMATION_CLI SOURCE_DIR BUILD_DIR
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

CLI = SRC = BUILD = None


def run(cli, *args, env=None, cwd="/"):
    full = dict(os.environ)
    full.pop("FORMATION_SCENARIOS", None)
    full.update(env or {})
    return subprocess.run([cli, *args], capture_output=True, text=True, timeout=300, cwd=cwd, env=full)


def cmake(*args):
    p = subprocess.run(["cmake", *args], capture_output=True, text=True, timeout=1200)
    if p.returncode != 0:
        raise AssertionError(f"cmake {' '.join(args)} exited {p.returncode}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")


def check_example_output(test, exe):
    p = subprocess.run([exe], capture_output=True, text=True, timeout=300)
    test.assertEqual(p.returncode, 0, p.stderr)
    # Its own controller was asked every step, and the library's navigator
    # brings the twenty across.
    m = re.search(r"keep_right decided (\d+) times", p.stdout)
    test.assertIsNotNone(m, p.stdout)
    test.assertGreater(int(m.group(1)), 20 * 100)
    test.assertRegex(p.stdout, r"velocity_potential: \d+ steps, arrived 20/20 at [0-9.]+ s \(all_arrived\), "
                               r"contacts 0 with robots, 0 with posts")


class Install(unittest.TestCase):
    def test_a_program_builds_against_the_installed_package(self):
        with tempfile.TemporaryDirectory() as prefix, tempfile.TemporaryDirectory() as build:
            cmake("--install", BUILD, "--prefix", prefix)
            for f in ("formationConfig.cmake", "formationConfigVersion.cmake", "formationTargets.cmake"):
                self.assertTrue(os.path.isfile(os.path.join(prefix, "lib", "cmake", "formation", f)), f)
            self.assertTrue(os.path.isfile(os.path.join(prefix, "include", "formation", "run", "runner.hpp")))
            # A layer's private headers stay in the source tree.
            for private in (("render", "chart.hpp"), ("render", "run_plots.hpp"), ("sim", "simulated_plant.hpp"),
                            ("world", "disc_grid.hpp"), ("io", "trajectory_writer.hpp"), ("study", "summary.hpp")):
                self.assertFalse(os.path.exists(os.path.join(prefix, "include", "formation", *private)), private)
            # The X80 driver's target brings neither the simulator nor the renderer.
            with open(os.path.join(prefix, "lib", "cmake", "formation", "formationTargets.cmake")) as f:
                targets = f.read()
            m = re.search(r'set_target_properties\(formation::hardware PROPERTIES.*?INTERFACE_LINK_LIBRARIES "([^"]*)"',
                          targets, re.S)
            self.assertIsNotNone(m, "formation::hardware's link libraries")
            self.assertEqual(sorted(m.group(1).split(";")), ["fmt::fmt", "formation::plant"])
            cmake("-S", os.path.join(SRC, "examples", "cpp"), "-B", build, f"-DCMAKE_PREFIX_PATH={prefix}")
            cmake("--build", build, "-j2")
            check_example_output(self, os.path.join(build, "keep_right"))

    def test_the_installed_python_module_imports_and_runs(self):
        with tempfile.TemporaryDirectory() as prefix:
            cmake("--install", BUILD, "--prefix", prefix)
            found = glob.glob(os.path.join(prefix, "lib", "python3*", "*-packages", "formation", "_core*.so"))
            self.assertEqual(len(found), 1, f"the module under {prefix}: {found}")
            env = dict(os.environ)
            env.pop("FORMATION_SCENARIOS", None)
            env["PYTHONPATH"] = os.path.dirname(os.path.dirname(found[0]))
            # A sanitized build's module needs the sanitizer's runtime first.
            if os.environ.get("FORMATION_TEST_PRELOAD"):
                env["LD_PRELOAD"] = os.environ["FORMATION_TEST_PRELOAD"]
                env["ASAN_OPTIONS"] = "detect_leaks=0"
            script = ("import formation, json\n"
                      "print(formation.scenarios_dir())\n"
                      "r = formation.run(formation.load('thesis/ch8-concave'))\n"
                      "print(r['metrics']['state_hash'])\n")
            with tempfile.TemporaryDirectory() as elsewhere:
                p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                                   cwd=elsewhere, env=env)
            self.assertEqual(p.returncode, 0, p.stderr)
            scenarios, state_hash = p.stdout.split()
            self.assertEqual(os.path.realpath(scenarios),
                             os.path.realpath(os.path.join(prefix, "share", "formation", "scenarios")))
            with open(os.path.join(SRC, "tests", "golden", "expected.json")) as f:
                expected = json.load(f)["scenarios/thesis/ch8-concave.yaml"]["state_hash"]
            self.assertEqual(state_hash, expected)

    def test_a_program_builds_with_the_source_tree_as_a_subdirectory(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "app"))
            with open(os.path.join(d, "app", "CMakeLists.txt"), "w") as f:
                f.write("cmake_minimum_required(VERSION 3.25)\nproject(app LANGUAGES CXX)\n"
                        "set(CMAKE_CXX_STANDARD 20)\n"
                        f"add_subdirectory({SRC} formation)\n"
                        f"add_executable(keep_right {os.path.join(SRC, 'examples', 'cpp', 'keep_right.cpp')})\n"
                        "target_link_libraries(keep_right PRIVATE formation::formation)\n")
            build = os.path.join(d, "build")
            cmake("-S", os.path.join(d, "app"), "-B", build, "-DCMAKE_BUILD_TYPE=Release")
            cmake("--build", build, "--target", "keep_right", "-j2")
            # The subproject's tests and benchmarks are not built unless asked.
            self.assertFalse(os.path.exists(os.path.join(build, "formation", "tests")))
            check_example_output(self, os.path.join(build, "keep_right"))

    def test_an_installed_cli_finds_its_scenarios_from_any_folder(self):
        with tempfile.TemporaryDirectory() as prefix:
            p = subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix], capture_output=True, text=True,
                               timeout=300)
            self.assertEqual(p.returncode, 0, p.stderr)
            cli = os.path.join(prefix, "bin", "formation")
            self.assertTrue(os.path.isfile(os.path.join(prefix, "share", "formation", "scenarios", "thesis",
                                                        "ch8-concave.yaml")))
            with tempfile.TemporaryDirectory() as elsewhere:
                p = run(cli, "list-scenarios", cwd=elsewhere)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn("thesis/ch8-concave", p.stdout)
                self.assertIn("hardware/x80-goal", p.stdout)
                p = run(cli, "validate", "thesis/ch8-concave", cwd=elsewhere)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn(os.path.join(prefix, "share", "formation", "scenarios"), p.stdout)

    def test_a_moved_source_tree_is_not_looked_for(self):
        # A copy of the CLI with no scenarios beside it lists none, whatever
        # the tree it was built in holds.
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "bin"))
            cli = os.path.join(d, "bin", "formation")
            shutil.copy(CLI, cli)
            p = run(cli, "list-scenarios", cwd=d)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertNotIn("thesis/ch8-concave", p.stdout)
            self.assertIn("no bundled scenarios", p.stderr)

    def test_formation_scenarios_names_the_folder(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "mine"))
            with open(os.path.join(d, "mine", "corridor.yaml"), "w") as f:
                f.write("description: my own corridor\ngoal: {position: [3, 0]}\nrobots:\n  - pose: [0, 0, 0]\n")
            p = run(CLI, "list-scenarios", env={"FORMATION_SCENARIOS": d})
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("mine/corridor", p.stdout)
            self.assertIn("my own corridor", p.stdout)
            self.assertNotIn("thesis/ch8-concave", p.stdout)
            self.assertEqual(run(CLI, "validate", "mine/corridor", env={"FORMATION_SCENARIOS": d}).returncode, 0)


if __name__ == "__main__":
    CLI, SRC, BUILD = (os.path.abspath(a) for a in sys.argv[1:4])
    unittest.main(argv=[sys.argv[0], "-v"])
