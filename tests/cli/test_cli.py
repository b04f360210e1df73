#!/usr/bin/env python3
"""The command line as a user meets it: exit codes, error format, verbs.

usage: test_cli.py FORMATION_CLI SOURCE_DIR
"""
import datetime
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import unittest

CLI = SRC = None
ERROR_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): error: .+")


def formation(*args, cwd=None, env=None):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300, cwd=cwd, env=env)


def project_version():
    """The version of project(formation VERSION ...) in CMakeLists.txt."""
    with open(os.path.join(SRC, "CMakeLists.txt")) as f:
        return re.search(r"project\(formation VERSION ([0-9.]+)", f.read())[1]


def head_commit():
    """The full hash of the source tree's HEAD, or None without git."""
    if not shutil.which("git"):
        return None
    p = subprocess.run(["git", "-C", SRC, "rev-parse", "HEAD"], capture_output=True, text=True)
    return p.stdout.strip() if p.returncode == 0 else None


# A progress line off a terminal (docs/outputs.md, "Progress").
PROGRESS_LINE = re.compile(r"^formation run: simulating: t \d+\.\d/200 s, arrived \d+/100, [0-9.]+ steps/s, "
                           r"\d+%, ETA (\d+s|\d+m\d\ds|\d+h\d\dm) at most \((\d+s|\d+m\d\ds|\d+h\d\dm) elapsed\)$")


class Cli(unittest.TestCase):
    def write(self, d, text, name="s.yaml"):
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_a_missing_scenario_is_bad_input(self):
        p = formation("run", "no/such/scenario.yaml")
        self.assertEqual(p.returncode, 2)
        self.assertIn("error:", p.stderr)

    def test_yaml_errors_are_file_line_column_and_exit_2_without_outputs(self):
        with tempfile.TemporaryDirectory() as d:
            path = self.write(d, "robots:\n  - pose: [0, 0, 0]\ngoal: {position: [1, 1]\n")
            out = os.path.join(d, "out")
            p = formation("run", path, "--out", out)
            self.assertEqual(p.returncode, 2)
            m = ERROR_LINE.match(p.stderr.splitlines()[0])
            self.assertIsNotNone(m, p.stderr)
            self.assertEqual(m["file"], path)
            self.assertFalse(os.path.exists(os.path.join(out, "metrics.json")))

    def test_every_semantic_error_is_reported_with_its_line(self):
        with tempfile.TemporaryDirectory() as d:
            path = self.write(d, "sim: {dt: -1}\ngoal: {position: [1, 1]}\nrobots:\n  - pose: [0, 0]\n"
                                 "controller: {type: warp_drive}\n")
            p = formation("validate", path)
            self.assertEqual(p.returncode, 2)
            lines = [ERROR_LINE.match(l) for l in p.stderr.splitlines()]
            self.assertTrue(all(lines), p.stderr)
            self.assertEqual(sorted(int(m["line"]) for m in lines), [1, 4, 5])

    def test_validate_and_list_scenarios(self):
        p = formation("validate", "thesis/ch8-concave")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("ok", p.stdout)
        p = formation("list-scenarios")
        self.assertEqual(p.returncode, 0)
        for name in ("thesis/ch8-no-obstacles", "thesis/ch8-one-obstacle", "thesis/ch8-concave",
                     "thesis/ch8-narrow-passage"):
            self.assertRegex(p.stdout, re.escape(name) + r"\s+\S+")

    def test_set_overrides_and_their_errors(self):
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", "thesis/ch8-no-obstacles", "--out", d, "--quiet", "--set", "sim.max_time=3",
                          "--set", "controller.params.k_a=1.5")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "metrics.json")) as f:
                m = json.load(f)
            self.assertEqual(m["steps"], 30)
            self.assertEqual(m["stop_reason"], "max_time")
            p = formation("run", "thesis/ch8-no-obstacles", "--out", d, "--set", "sim.dt=-1")
            self.assertEqual(p.returncode, 2)
            self.assertIn("--set sim.dt=-1", p.stderr)
            p = formation("run", "thesis/ch8-no-obstacles", "--out", d, "--set", "nonsense")
            self.assertEqual(p.returncode, 2)

    def test_seed_and_default_output_directory(self):
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", os.path.join(SRC, "scenarios", "thesis", "ch8-no-obstacles.yaml"), "--quiet",
                          "--seed", "5", "--no-trajectory", cwd=d)
            self.assertEqual(p.returncode, 0, p.stderr)
            out = os.path.join(d, "out", "thesis", "ch8-no-obstacles")
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            self.assertEqual(m["seed"], 5)
            self.assertFalse(os.path.exists(os.path.join(out, "trajectory.csv")))
            for key in ("scenario", "controller", "seed", "dt", "steps", "sim_time", "wall_time", "stop_reason",
                        "all_arrived", "arrived_count", "obstacle_collisions", "robot_collisions",
                        "min_obstacle_clearance", "min_robot_separation", "robots"):
                self.assertIn(key, m)
            self.assertIsNone(m["min_robot_separation"])  # one robot: nothing to measure
            for key in ("id", "name", "role", "radius", "v_max", "omega_max", "arrived", "arrival_time",
                        "path_length", "obstacle_collisions", "robot_collisions"):
                self.assertIn(key, m["robots"][0])

    def test_version_is_the_projects_and_names_the_commit(self):
        p = formation("--version")
        self.assertEqual(p.returncode, 0, p.stderr)
        m = re.fullmatch(r"formation (\S+) \(commit (\S+)\)\n", p.stdout)
        self.assertIsNotNone(m, p.stdout)
        self.assertEqual(m[1], project_version())
        self.check_commit(m[2])

    def check_commit(self, commit):
        head = head_commit()
        if head is None:
            self.assertEqual(commit, "unknown")
            return
        # git describe: HASH or TAG-N-gHASH, "-dirty" with uncommitted changes.
        m = re.search(r"([0-9a-f]{7,40})(-dirty)?$", commit)
        self.assertIsNotNone(m, commit)
        if not head.startswith(m[1]):
            # A binary built before HEAD was committed rightly names the
            # commit it was built from (make test rebuilds first); one built
            # after must name HEAD, not the commit it was configured at.
            committed = subprocess.run(["git", "-C", SRC, "log", "-1", "--format=%ct"], capture_output=True,
                                       text=True).stdout.strip()
            if committed and os.path.getmtime(CLI) < int(committed):
                self.skipTest(f"the CLI was built before HEAD was committed; rebuild it to check its commit")
            self.fail(f"{commit} is not HEAD {head}")

    def test_metrics_record_provenance_and_what_each_controller_ran_with(self):
        with tempfile.TemporaryDirectory() as d:
            before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
            # A prescribed leader (v 0.4 m/s, omega 0) and four followers.
            p = formation("run", "thesis/ch9-platoon", "--out", d, "--quiet", "--threads", "2",
                          "--set", "sim.max_time=2", "--set", "controller.follower.v_max=0.7")
            self.assertEqual(p.returncode, 0, p.stderr)
            after = datetime.datetime.now(datetime.timezone.utc)
            with open(os.path.join(d, "metrics.json")) as f:
                m = json.load(f)
        self.assertEqual(m["version"], project_version())
        self.assertEqual(m["backend"], "sim")
        self.assertNotIn("addresses", m)  # only on real robots
        self.assertEqual(m["threads"], 2)
        self.assertEqual(m["host"], socket.gethostname())
        self.assertRegex(m["start_time"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$")
        start = datetime.datetime.strptime(m["start_time"], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=datetime.timezone.utc)
        self.assertTrue(before <= start <= after, (before, start, after))
        leader, *followers = m["robots"]
        self.assertEqual((leader["role"], leader["v_max"], leader["omega_max"]), ("leader", 0.4, 0.0))
        for r in followers:
            self.assertEqual((r["role"], r["v_max"], r["omega_max"]), ("follower", 0.7, 1.5))
        for r in m["robots"]:
            self.assertNotIn("address", r)
            self.assertGreaterEqual(r["drive_v_max"], r["v_max"])
            self.assertGreaterEqual(r["drive_omega_max"], r["omega_max"])
        # A navigator: its controller.params.
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", "thesis/ch8-no-obstacles", "--out", d, "--quiet", "--set", "sim.max_time=1",
                          "--set", "controller.params.v_max=0.3", "--set", "controller.params.omega_max=0.7")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "metrics.json")) as f:
                r = json.load(f)["robots"][0]
        self.assertEqual((r["v_max"], r["omega_max"]), (0.3, 0.7))
        self.assertEqual((r["drive_v_max"], r["drive_omega_max"]), (1.0, 6.0))  # the X80's drive
        self.check_commit(m["commit"])  # last: it skips when the CLI was built before HEAD

    def test_progress_lines_off_a_terminal_and_none_when_quiet_or_short(self):
        # About 6 s of work in the test build: lines every 0.3 s after the first 2 s.
        env = dict(os.environ, FORMATION_PROGRESS_INTERVAL="0.3")
        with tempfile.TemporaryDirectory() as d:
            args = ("run", "thesis/ch10-circle-swap-100", "--out", d, "--no-trajectory", "--set", "sim.max_time=200")
            p = formation(*args, env=env)
            self.assertEqual(p.returncode, 0, p.stderr)
            lines = [l for l in p.stderr.splitlines() if l.startswith("formation run:")]
            self.assertGreaterEqual(len(lines), 2, p.stderr)
            for line in lines:
                self.assertRegex(line, PROGRESS_LINE)
            self.assertNotIn("\r", p.stderr)  # plain lines, nothing rewritten in place
            self.assertNotIn("\x1b", p.stderr)
            times = [float(re.search(r" t (\d+\.\d)/", l)[1]) for l in lines]
            self.assertEqual(times, sorted(times))
            self.assertTrue(all(0 < t <= 200 for t in times), times)
            self.assertTrue(p.stdout.startswith("thesis/ch10-circle-swap-100 "), p.stdout)  # the summary, apart
            q = formation(*args, "--quiet", env=env)
            self.assertEqual(q.returncode, 0, q.stderr)
            # (The sanitized test build may add its own report to stderr.)
            self.assertEqual([l for l in q.stderr.splitlines() if l.startswith("formation")], [], q.stderr)
            self.assertEqual(q.stdout, "")
            # Work shorter than two seconds shows none.
            r = formation("run", "thesis/ch8-no-obstacles", "--out", d, "--set", "sim.max_time=5", env=env)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertNotIn("formation run:", r.stderr)
        bad = formation("run", "thesis/ch8-no-obstacles", "--quiet", env=dict(os.environ,
                                                                              FORMATION_PROGRESS_INTERVAL="soon"))
        self.assertEqual(bad.returncode, 2)
        self.assertIn("FORMATION_PROGRESS_INTERVAL", bad.stderr)

    def test_the_summary_of_a_formation_run(self):
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", "thesis/ch9-platoon", "--out", d, "--no-trajectory")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "metrics.json")) as f:
                m = json.load(f)
        f = m["formation"]
        # The leader alone has a goal: its arrival, not "arrived 1/5".
        self.assertRegex(p.stdout, r"leader 'leader' arrived at \d+\.\d s; 4 followers, no goals of their own")
        self.assertNotRegex(p.stdout, r"arrived 1/5")
        self.assertIn(f"formation platoon: error final {f['final_error']:.3f} m, rms {f['rms_error']:.3f} m, "
                      f"max {f['max_error']:.3f} m (from 25 s)", p.stdout)
        self.assertIn("reconfigurations: none", p.stdout)
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", "thesis/ch9-x80-v-narrow-passage", "--out", d, "--no-trajectory")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "metrics.json")) as f:
                events = json.load(f)["formation"]["reconfigurations"]
        self.assertGreater(len(events), 0)
        # The followers share the leader's goal here: how many are there is said, not read as a failure.
        self.assertRegex(p.stdout, r"leader 'leader' arrived at \d+\.\d s; 2 followers, [0-2]/2 at their goal "
                                   r"\(the run ends when the leader arrives\)\n")
        self.assertIn(f"reconfigurations: {len(events)}\n", p.stdout)
        for e in events:
            angle = lambda a: f" {a:.3g} deg" if a is not None else ""
            self.assertIn(f"{e['time']:.1f} s: {e['from']}{angle(e['from_angle_deg'])} -> "
                          f"{e['to']}{angle(e['to_angle_deg'])} ({e['why']})", p.stdout)

    def test_the_summary_of_a_swarm_counts_the_robots_with_goals(self):
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", "thesis/ch10-swarm-3", "--out", d, "--no-trajectory")
            self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"\n  arrived 1/3 \(the run stops at the first arrival\)\n")
        self.assertIn("collisions 0 obstacle / 0 robot", p.stdout)

    def test_every_option_of_every_subcommand_shows_its_default(self):
        subcommands = ("run", "render", "validate", "list-scenarios", "params", "bench", "new", "x80-emulator",
                       "teleop", "sweep")
        for sub in subcommands:
            p = formation(sub, "--help")
            self.assertEqual(p.returncode, 0, p.stderr)
            lines = p.stdout.splitlines()
            options = [k for k, l in enumerate(lines) if re.match(r"^  -", l)]
            self.assertTrue(options, sub)
            for k in options:
                # "  --name TYPE=DEFAULT   description", the description maybe on the next line.
                head, _, text = lines[k].strip().partition("  ")
                if not text and k + 1 < len(lines) and not lines[k + 1].startswith("  -"):
                    text = lines[k + 1].strip()
                name, *kind = head.split(" ", 1)
                if not kind or "REQUIRED" in kind[0]:
                    continue  # a flag (off unless given), or an option that must be given
                self.assertTrue("=" in kind[0] or "default" in text, f"{sub} {name}: no default shown: {lines[k]}")

    def test_range_noise_is_seeded(self):
        hashes = []
        for seed in ("3", "3", "4"):
            with tempfile.TemporaryDirectory() as d:
                p = formation("run", "thesis/ch8-one-obstacle", "--out", d, "--quiet", "--seed", seed,
                              "--set", "robots.0.range_noise_sd=0.03")
                self.assertEqual(p.returncode, 0, p.stderr)
                with open(os.path.join(d, "metrics.json")) as f:
                    hashes.append(json.load(f)["state_hash"])
        self.assertEqual(hashes[0], hashes[1])
        self.assertNotEqual(hashes[0], hashes[2])

    def test_params_lists_every_parameter_with_its_default(self):
        p = formation("params", "velocity_potential")
        self.assertEqual(p.returncode, 0)
        for key, default in (("v_max", "0.4"), ("omega_max", "0.5"), ("k_a", "0.8"), ("goal_radius", "1")):
            self.assertRegex(p.stdout, rf"\b{key}\s+{re.escape(default)}\b")
        self.assertEqual(formation("params", "nonsense").returncode, 2)
        lf = formation("params", "leader_follower")
        self.assertEqual(lf.returncode, 0)
        for key, default in (("k", "1"), ("k_p", "0.3"), ("k_d", "0.3"), ("avoid_radius", "0.3"), ("v_max", "0.4")):
            self.assertRegex(lf.stdout, rf"\b{key}\s+{re.escape(default)}\b")

    def test_a_formation_run_reports_its_errors_and_reshaping(self):
        with tempfile.TemporaryDirectory() as d:
            p = formation("run", "thesis/ch9-x80-v-narrow-passage", "--out", d, "--quiet")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "metrics.json")) as f:
                m = json.load(f)
        self.assertEqual(m["controller"], "leader_follower")
        self.assertEqual(m["stop_reason"], "leader_arrived")
        self.assertEqual([r["role"] for r in m["robots"]], ["leader", "follower", "follower"])
        f = m["formation"]
        for key in ("rms_error", "max_error", "final_error", "reconfigurations"):
            self.assertIn(key, f)
        self.assertGreaterEqual(f["max_error"], f["rms_error"])
        for e in f["reconfigurations"]:
            self.assertEqual(sorted(e), ["from", "from_angle_deg", "time", "to", "to_angle_deg", "why"])

    def test_bench_json(self):
        p = formation("bench", "--steps", "50", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        b = json.loads(p.stdout)
        for key in ("robots", "steps", "threads", "wall_time", "robot_steps_per_s", "rays_per_s", "peak_rss_bytes"):
            self.assertIn(key, b)
        self.assertEqual(b["steps"], 50)
        self.assertGreater(b["robot_steps_per_s"], 0)

    def test_bench_steps_each_standard_world_on_two_threads(self):
        for world in ("open", "cave", "clutter"):
            p = formation("bench", "--world", world, "--robots", "300", "--steps", "3", "--threads", "2", "--json")
            self.assertEqual(p.returncode, 0, p.stderr)
            b = json.loads(p.stdout)
            self.assertEqual((b["robots"], b["steps"], b["threads"], b["world"]), (300, 3, 2, world))
            # Every ray of every sensor: 32 per X80 per step.
            self.assertGreater(b["rays_per_s"], 31 * b["robot_steps_per_s"])
            self.assertGreater(b["rss_bytes"], 0)
            self.assertGreaterEqual(b["peak_rss_bytes"], b["rss_bytes"])  # a peak is never below the present
        p = formation("bench", "--world", "nowhere")
        self.assertEqual(p.returncode, 2)

    def test_threads_do_not_change_the_trajectory_and_big_runs_are_thinned(self):
        with tempfile.TemporaryDirectory() as d:
            path, p = self.new(d, "swarm.yaml", "--robots", "1200", "--world", "open", "--seed", "2")
            self.assertEqual(p.returncode, 0, p.stderr)
            outs = []
            for threads in ("1", "2"):
                out = os.path.join(d, "t" + threads)
                p = formation("run", path, "--out", out, "--threads", threads, "--set", "sim.max_time=1")
                self.assertEqual(p.returncode, 0, p.stderr)
                # 1200 robots: one recorded step in 2 unless asked.
                self.assertIn("keeps one step in 2", p.stderr)
                outs.append(out)
            with open(os.path.join(outs[0], "trajectory.csv"), "rb") as a, \
                    open(os.path.join(outs[1], "trajectory.csv"), "rb") as b:
                one, two = a.read(), b.read()
            self.assertEqual(one, two)
            times = {line.split(b",")[0] for line in one.splitlines()[1:]}
            self.assertEqual(len(times), 6)  # t = 0, then after steps 2, 4, 6, 8, 10
            with open(os.path.join(outs[0], "metrics.json")) as a, open(os.path.join(outs[1], "metrics.json")) as b:
                m1, m2 = json.load(a), json.load(b)
            for key in ("min_robot_separation", "min_obstacle_clearance", "robot_collisions", "state_hash"):
                self.assertEqual(m1[key], m2[key])

    def new(self, d, name, *args):
        """formation new ... --out d/name; the written path and the process."""
        path = os.path.join(d, name)
        return path, formation("new", *args, "--out", path)

    def test_new_writes_scenarios_that_validate_and_run(self):
        check = os.path.join(SRC, "tools", "check_run.py")
        with tempfile.TemporaryDirectory() as d:
            for world in ("open", "cave", "clutter"):
                path, p = self.new(d, world + ".yaml", "--robots", "20", "--world", world, "--seed", "3")
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertEqual(len(p.stdout.splitlines()), 1, p.stdout)  # one line saying what was written
                self.assertIn(path, p.stdout)
                with open(path) as f:
                    text = f.read()
                self.assertEqual(len(re.findall(r"pose: \[", text)), 20)  # every robot listed by pose
                if world == "cave":
                    png = os.path.join(d, "cave-cave.png")
                    self.assertTrue(os.path.exists(png))
                    self.assertIn('image: "cave-cave.png"', text)  # relative to the YAML
                    with open(png, "rb") as f:
                        self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
                v = formation("validate", path)
                self.assertEqual(v.returncode, 0, v.stderr)
                self.assertIn("20 robots", v.stdout)
                out = os.path.join(d, "run-" + world)
                r = formation("run", path, "--out", out, "--quiet", "--set", "sim.max_time=2")
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(os.path.join(out, "metrics.json")) as f:
                    m = json.load(f)
                self.assertEqual(m["steps"], 20)
                self.assertEqual(len(m["robots"]), 20)
                # The run's own scenario.yaml: the scenario as run, --set applied.
                c = subprocess.run([sys.executable, check, out], capture_output=True, text=True, cwd=SRC, timeout=300)
                self.assertEqual(c.returncode, 0, c.stdout + c.stderr)

    def test_new_in_a_scenario_files_world(self):
        with tempfile.TemporaryDirectory() as d:
            path, p = self.new(d, "concave.yaml", "--robots", "12", "--world", "thesis/ch8-concave")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(path) as f:
                text = f.read()
            self.assertIn("goal: {position: [6, 0]", text)  # the file's goal, common to all
            self.assertIn("polygon:", text)  # and its obstacle
            self.assertEqual(len(re.findall(r"pose: \[", text)), 12)
            self.assertEqual(formation("validate", path).returncode, 0)
            r = formation("run", path, "--out", os.path.join(d, "run"), "--quiet", "--set", "sim.max_time=2")
            self.assertEqual(r.returncode, 0, r.stderr)
            path, p = self.new(d, "goal.yaml", "--robots", "12", "--world", "thesis/ch8-concave", "--goal", "7,2")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(path) as f:
                self.assertIn("goal: {position: [7, 2]", f.read())

    def test_new_in_a_files_world_keeps_its_controller_sim_and_formation(self):
        with tempfile.TemporaryDirectory() as d:
            world = self.write(d, """name: mine/v
sim: {dt: 0.05, max_time: 77, stop: leader_arrived}
world:
  bounds: {min: [-6, -6], max: [14, 6]}
  obstacles:
    - circle: {center: [9, 3], radius: 0.5}
robots:
  - {name: boss, pose: [2, 0, 0], goal: {position: [12, 0], tolerance: 0.3}}
  - {name: f1, pose: [1, 1, 0]}
controller:
  type: leader_follower
  params: {v_max: 0.3, omega_max: 0.6}
  follower: {k: 2, v_max: 0.5}
formation:
  shape: v
  spacing: 0.9
  angle_deg: 35
  reference: predecessor
  settle_time: 4
""", "world.yaml")
            path, p = self.new(d, "v7.yaml", "--robots", "7", "--world", world)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("kept", p.stderr)  # says what it kept and what it replaced
            with open(path) as f:
                text = f.read()
            for line in ("sim: {dt: 0.05, max_time: 77, stop: leader_arrived}", "  type: leader_follower",
                         "  shape: v", "  spacing: 0.9", "  angle_deg: 35", "  reference: predecessor",
                         "  settle_time: 4", '  leader: "boss"'):
                self.assertIn(line, text)
            self.assertRegex(text, r"params: \{v_max: 0\.3, omega_max: 0\.6\}")
            self.assertRegex(text, r"follower: \{k: 2, v_max: 0\.5\}")
            v = formation("validate", path)
            self.assertEqual(v.returncode, 0, v.stderr)
            self.assertIn("7 robots", v.stdout)
            out = os.path.join(d, "run")
            r = formation("run", path, "--out", out, "--quiet", "--set", "sim.max_time=1")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            self.assertEqual(m["controller"], "leader_follower")
            self.assertEqual(m["dt"], 0.05)
            self.assertEqual([r["role"] for r in m["robots"]], ["leader"] + ["follower"] * 6)
            self.assertEqual(m["robots"][0]["name"], "boss")
            self.assertEqual((m["robots"][0]["v_max"], m["robots"][1]["v_max"]), (0.3, 0.5))
            self.assertEqual(m["formation"]["shape"], "v")
            self.assertEqual(m["formation"]["reference"], "predecessor")
            self.assertEqual(m["robot_collisions"], 0)
            self.assertEqual(m["obstacle_collisions"], 0)
            # More followers than the world has slots for: refused, saying why.
            path, p = self.new(d, "v99.yaml", "--robots", "99", "--world", world)
            self.assertEqual(p.returncode, 2)
            self.assertIn("slot", p.stderr)
            self.assertFalse(os.path.exists(path))
            # Without a formation, the file's controller and sim stay too.
            path, p = self.new(d, "c.yaml", "--robots", "6", "--world", "thesis/ch8-concave")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(path) as f:
                text = f.read()
            self.assertIn("  type: velocity_potential", text)
            self.assertNotIn("self_organizing", text)

    def test_new_world_families_are_certified_runnable_scenarios(self):
        check = os.path.join(SRC, "tools", "check_run.py")
        with tempfile.TemporaryDirectory() as d:
            p = formation("new", "--list-worlds")
            self.assertEqual(p.returncode, 0, p.stderr)
            for family in ("trap", "gap", "rooms", "maze", "clutter", "cave"):
                self.assertRegex(p.stdout, rf"(?m)^{family}: ", family)
            self.assertIn("  mouth ", p.stdout)
            for family, extra in (("trap", []), ("gap", []), ("rooms", ["--team", "swarm", "--robots", "3"]),
                                  ("maze", ["--team", "platoon"]), ("clutter", ["--family"]), ("cave", ["--family"])):
                path, p = self.new(d, family + ".yaml", "--world", family, "--seed", "3", *extra)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn(path, p.stdout)
                self.assertIn(family + " world (", p.stdout)  # the family's, not the standard world
                with open(path) as f:
                    text = f.read()
                self.assertIn("certified", text)
                lengths = [float(x) for x in re.findall(r"shortest_path: ([0-9.]+)", text)]
                self.assertEqual(len(lengths), len(re.findall(r"pose: \[", text)))
                self.assertTrue(all(x > 0 for x in lengths), lengths)
                if family == "cave":
                    self.assertTrue(os.path.exists(os.path.join(d, "cave-cave.png")))
                v = formation("validate", path)
                self.assertEqual(v.returncode, 0, v.stderr)
                out = os.path.join(d, "run-" + family)
                r = formation("run", path, "--out", out, "--quiet", "--set", "sim.max_time=3")
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(os.path.join(out, "metrics.json")) as f:
                    m = json.load(f)
                for rb, length in zip(m["robots"], lengths):
                    self.assertEqual(rb["shortest_path"], length)
                    self.assertAlmostEqual(rb["path_ratio"], rb["path_length"] / length, places=12)
                self.assertEqual(m["obstacle_collisions"], 0)
                c = subprocess.run([sys.executable, check, out], capture_output=True, text=True, cwd=SRC, timeout=300)
                self.assertEqual(c.returncode, 0, c.stdout + c.stderr)
            # The gap, seed 3, run to its end (its 0.66 m gap holds the
            # velocity potential for the 600 s: certified solvable is not solved).
            out = os.path.join(d, "run-gap-full")
            r = formation("run", os.path.join(d, "gap.yaml"), "--out", out, "--quiet", "--no-trajectory")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            self.assertIn(m["stop_reason"], ("all_arrived", "max_time"))
            self.assertGreater(m["robots"][0]["path_ratio"], 0.0)
            # The same options give the same file; another seed another.
            texts = []
            for name, seed in (("a.yaml", "5"), ("b.yaml", "5"), ("c.yaml", "6")):
                path, p = self.new(d, name, "--world", "trap", "--seed", seed, "--param", "depth=2:3", "--quiet")
                self.assertEqual(p.returncode, 0, p.stderr)
                with open(path) as f:
                    texts.append(f.read())
            self.assertEqual(texts[0], texts[1])
            self.assertNotEqual(texts[0], texts[2])
            self.assertIn("--param depth=2:3", texts[0])
            # Bad options: exit 2, a message, nothing written.
            target = os.path.join(d, "bad.yaml")
            for args in (["--world", "gap", "--param", "depth=2"],        # not the gap's
                         ["--world", "gap", "--param", "width=2:1"],      # the wrong way round
                         ["--world", "gap", "--param", "width=0.1"],      # below its limit
                         ["--world", "gap", "--param", "width=wide"],
                         ["--world", "gap", "--param", "width"],
                         ["--world", "gap", "--param", "width=1", "--param", "width=2"],
                         ["--world", "rooms", "--param", "rooms=1.5"],
                         ["--world", "trap", "--team", "crowd"],
                         ["--world", "trap", "--robots", "3"],            # single is one robot
                         ["--world", "trap", "--team", "v", "--robots", "1"],
                         ["--world", "trap", "--team", "swarm", "--robots", "101"],
                         ["--world", "trap", "--goal", "1,1"],
                         ["--world", "open", "--team", "swarm", "--robots", "3"],
                         ["--world", "maze", "--param", "grid=1", "--team", "v", "--robots", "5"],
                         ["--world", "gap"]):                             # no --out
                p = formation("new", *args, *(["--out", target] if args != ["--world", "gap"] else []))
                self.assertEqual(p.returncode, 2, f"{args}: {p.stdout} {p.stderr}")
                self.assertIn("error", p.stderr, args)
                self.assertFalse(os.path.exists(target), args)

    def test_new_is_deterministic_in_its_seed(self):
        with tempfile.TemporaryDirectory() as d:
            texts = []
            for name, seed in (("a.yaml", "5"), ("b.yaml", "5"), ("c.yaml", "6")):
                path, p = self.new(d, name, "--robots", "30", "--world", "clutter", "--seed", seed)
                self.assertEqual(p.returncode, 0, p.stderr)
                with open(path) as f:
                    texts.append(f.read())
            self.assertEqual(texts[0], texts[1])
            self.assertNotEqual(texts[0], texts[2])

    def test_new_bad_input_is_exit_2(self):
        with tempfile.TemporaryDirectory() as d:
            blocker = os.path.join(d, "file")
            with open(blocker, "w") as f:
                f.write("not a directory")
            cases = [
                ("--robots", "0", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "many", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "5", "--world", "moon", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "5", "--out", os.path.join(blocker, "x.yaml")),  # unwritable
                ("--robots", "100000", "--world", "thesis/ch8-narrow-passage", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "5", "--goal", "north", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "5", "--goal", "50,50", "--out", os.path.join(d, "x.yaml")),  # outside the arena
                ("--robots", "5", "--area-per-robot", "0.1", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "5", "--world", "thesis/ch8-concave", "--area-per-robot", "3", "--out",
                 os.path.join(d, "x.yaml")),
                ("--robots", "5", "--seed", "-1", "--out", os.path.join(d, "x.yaml")),
                ("--robots", "5"),  # no --out
            ]
            for args in cases:
                p = formation("new", *args)
                self.assertEqual(p.returncode, 2, f"{args}: {p.stdout} {p.stderr}")
                self.assertTrue(p.stderr.strip(), args)
            self.assertFalse(os.path.exists(os.path.join(d, "x.yaml")))

    def test_params_lists_every_section_of_the_file(self):
        p = formation("params")
        self.assertEqual(p.returncode, 0, p.stderr)
        for key in ("sim.dt", "sim.max_time", "sim.stop", "formation.spacing", "formation.view_side",
                    "controller.follower.leader_frame", "controller.params.k_a", "controller.params.zeta",
                    "world.map.origin", "robots[].pose", "goal.tolerance"):
            self.assertRegex(p.stdout, rf"(?m)^{re.escape(key)}  \(", key)
        p = formation("params", "sim")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("sim.dt  (number, s, default 0.1, > 0 and <= 1)", p.stdout)
        self.assertNotIn("formation.", p.stdout)
        p = formation("params", "formation", "--markdown")
        self.assertTrue(p.stdout.startswith("| key | type | unit | default | range | meaning |"), p.stdout[:80])
        self.assertIn("| `formation.angle_deg` | number | deg | 30 | >= 0 and <= 89 |", p.stdout)
        self.assertEqual(formation("params", "nowhere").returncode, 2)

    def test_validate_takes_overrides_as_run_does(self):
        p = formation("validate", "thesis/ch8-concave", "--set", "sim.dt=0.05")
        self.assertEqual(p.returncode, 0, p.stderr)
        p = formation("validate", "thesis/ch8-concave", "--set", "sim.dt=-1")
        self.assertEqual(p.returncode, 2)
        self.assertTrue(p.stderr.startswith("--set sim.dt=-1:1:1: error: sim.dt: -1 must be > 0"), p.stderr)

    def test_another_controller_type_on_a_tuned_file_warns_once(self):
        # The README's own example: the concave world's velocity-potential
        # tuning left behind by --set controller.type=apf.
        p = formation("validate", "thesis/ch8-concave", "--set", "controller.type=apf")
        self.assertEqual(p.returncode, 0, p.stderr)
        warnings = [l for l in p.stderr.splitlines() if ": warning: " in l]
        self.assertEqual(len(warnings), 1, p.stderr)
        self.assertTrue(warnings[0].startswith("--set controller.type=apf:1:1: warning:"), warnings[0])
        self.assertIn("controller.params.k_a", warnings[0])

    def test_unknown_verbs_and_options_are_bad_input(self):
        self.assertEqual(formation("fly").returncode, 2)
        self.assertEqual(formation("run", "thesis/ch8-concave", "--warp").returncode, 2)


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0], "-v"])
