#!/usr/bin/env python3
"""formation sweep: a study as a file, through the command line.

Small sweeps of bundled scenarios with a short sim.max_time (the test build
is sanitized): the files and their columns, determinism across --jobs,
resume after SIGKILL and SIGINT, shards merged equal to the whole, bad
specs at FILE:LINE:COLUMN.

usage: test_sweep.py FORMATION_CLI SOURCE_DIR
"""
import csv
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

CLI = SRC = None
ERROR_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): error: .+", re.M)

SPEC = """\
name: tiny
worlds:
  - scenario: thesis/ch8-no-obstacles
  - scenario: thesis/ch8-one-obstacle
seeds: {from: 1, count: 2}
controllers:
  - {name: thesis}
  - {name: apf, set: {controller.type: apf}}
set: {sim.max_time: 4}
grid:
  controller.params.k_a: [0.5, 1.0]
"""


def formation(*args, timeout=600):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=timeout)


def rows(d):
    with open(os.path.join(d, "runs.jsonl")) as f:
        return [json.loads(line) for line in f]


def without_wall(rs):
    """Rows as a run's inputs and results decide them: the wall time apart."""
    return [{k: v for k, v in r.items() if k != "wall_time"} for r in rs]


class Sweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, text, name="spec.yaml"):
        path = os.path.join(self.d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def sweep(self, spec, out, *extra):
        return formation("sweep", spec, "--out", os.path.join(self.d, out), "--quiet", *extra)

    def test_a_small_sweep_writes_rows_summary_and_plots(self):
        spec = self.write(SPEC)
        p = formation("sweep", spec, "--out", os.path.join(self.d, "out"), "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("16 runs (0 resumed)", p.stdout)
        out = os.path.join(self.d, "out")
        rs = rows(out)
        self.assertEqual([r["index"] for r in rs], list(range(16)))
        self.assertEqual(len({r["key"] for r in rs}), 16)
        first = rs[0]
        self.assertEqual(first["world"], "thesis/ch8-no-obstacles")
        self.assertEqual(first["controller"], "thesis")
        self.assertEqual(first["seed"], 1)
        self.assertEqual(first["grid"], [["controller.params.k_a", "0.5"]])
        self.assertEqual(first["overrides"], [["sim.max_time", "4"], ["controller.params.k_a", "0.5"]])
        for key in ("stop_reason", "robots", "arrived", "all_arrived", "leader_arrived", "sim_time", "steps",
                    "wall_time", "path_median", "path_max", "obstacle_collisions", "robot_collisions",
                    "min_clearance", "min_separation", "time_to_arrive"):
            self.assertIn(key, first)
        self.assertEqual(first["stop_reason"], "max_time")
        self.assertAlmostEqual(first["sim_time"], 4.0)
        self.assertEqual(first["steps"], 40)
        self.assertEqual(rs[4]["controller"], "apf")
        # The same seed, the same world: seeds are the innermost loop.
        self.assertEqual(rs[1]["seed"], 2)
        with open(os.path.join(out, "runs.csv")) as f:
            table = list(csv.DictReader(f))
        self.assertEqual(len(table), 16)
        self.assertEqual(table[0]["grid.controller.params.k_a"], "0.5")
        self.assertEqual(table[0]["overrides"], "sim.max_time=4;controller.params.k_a=0.5")
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["runs"], 16)
        self.assertEqual(len(summary["groups"]), 8)
        g = summary["groups"][0]
        self.assertEqual(g["runs"], 2)
        self.assertEqual(g["successes"], 0)  # 4 s is too short to arrive
        self.assertEqual(g["success_interval"][0], 0.0)
        self.assertAlmostEqual(g["success_interval"][1], 0.65762, places=4)  # Wilson's 0/2
        with open(os.path.join(out, "summary.md")) as f:
            md = f.read()
        self.assertIn("## thesis/ch8-one-obstacle", md)
        self.assertIn("| apf | controller.params.k_a=1.0 | 2 | 0/2 (0 %) |", md)
        with open(os.path.join(out, "summary.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 8)
        plots = sorted(os.listdir(os.path.join(out, "plots")))
        for stem in ("success-thesis-ch8-no-obstacles-controller-params-k_a", "time-thesis-ch8-one-obstacle"):
            for ext in (".png", ".svg"):
                self.assertIn(stem + ext, plots)
        with open(os.path.join(out, "plots", "time-thesis-ch8-one-obstacle.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        # Every run of a bundled scenario reproduces with formation run and the row's --set.
        r = rs[5]
        sets = [a for k, v in r["overrides"] for a in ("--set", f"{k}={v}")]
        run_dir = os.path.join(self.d, "one")
        p = formation("run", r["world"], "--seed", str(r["seed"]), *sets, "--out", run_dir, "--quiet",
                      "--no-trajectory")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(run_dir, "metrics.json")) as f:
            m = json.load(f)
        self.assertAlmostEqual(m["sim_time"], r["sim_time"])

    def test_rows_do_not_depend_on_jobs(self):
        spec = self.write(SPEC)
        self.assertEqual(self.sweep(spec, "j1", "--jobs", "1").returncode, 0)
        self.assertEqual(self.sweep(spec, "j2", "--jobs", "2").returncode, 0)
        self.assertEqual(without_wall(rows(os.path.join(self.d, "j1"))), without_wall(rows(os.path.join(self.d, "j2"))))

    def test_a_rerun_resumes_and_a_changed_spec_is_refused(self):
        spec = self.write(SPEC)
        self.assertEqual(self.sweep(spec, "out").returncode, 0)
        before = rows(os.path.join(self.d, "out"))
        p = formation("sweep", spec, "--out", os.path.join(self.d, "out"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("16 runs (16 resumed)", p.stdout)
        self.assertEqual(rows(os.path.join(self.d, "out")), before, "nothing rerun")
        changed = self.write(SPEC.replace("max_time: 4", "max_time: 5"), "changed.yaml")
        p = self.sweep(changed, "out")
        self.assertEqual(p.returncode, 2)
        self.assertIn("holds a sweep of another spec", p.stderr)
        # Nor a directory of anything else.
        other = os.path.join(self.d, "other")
        os.mkdir(other)
        with open(os.path.join(other, "notes.txt"), "w") as f:
            f.write("mine\n")
        p = formation("sweep", spec, "--out", other, "--quiet")
        self.assertEqual(p.returncode, 2)
        self.assertIn("not a sweep's directory", p.stderr)

    def slow_spec(self):
        # 30 runs of a few tenths of a second each in the sanitized build.
        return self.write("worlds: [{scenario: thesis/ch8-one-obstacle}]\nseeds: {from: 1, count: 30}\n"
                          "set: {sim.max_time: 60}\n", "slow.yaml")

    def start_and_wait_for_rows(self, spec, out, n, *extra):
        proc = subprocess.Popen([CLI, "sweep", spec, "--out", out, "--quiet", *extra], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 300
        while time.time() < deadline:
            try:
                with open(os.path.join(out, "runs.jsonl")) as f:
                    if sum(1 for _ in f) >= n:
                        return proc
            except FileNotFoundError:
                pass
            if proc.poll() is not None:
                break
            time.sleep(0.05)
        proc.kill()
        raise AssertionError(f"no {n} rows in {out}: {proc.communicate()}")

    def test_resume_after_sigkill_loses_no_row_and_duplicates_none(self):
        spec = self.slow_spec()
        out = os.path.join(self.d, "out")
        proc = self.start_and_wait_for_rows(spec, out, 3, "--jobs", "2")
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
        with open(os.path.join(out, "runs.jsonl")) as f:
            finished = [json.loads(line) for line in f if line.endswith("\n")]
        self.assertGreaterEqual(len(finished), 3)
        self.assertLess(len(finished), 30, "killed mid-sweep")
        # A row torn by the kill, as a write cut short would leave it.
        with open(os.path.join(out, "runs.jsonl"), "a") as f:
            f.write('{"index": 29, "key": "tor')
        p = self.sweep(spec, "out", "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        after = rows(out)
        self.assertEqual([r["index"] for r in after], list(range(30)), "every run once")
        by_index = {r["index"]: r for r in after}
        for r in finished:
            self.assertEqual(by_index[r["index"]], r, "a finished row is kept as it was")

    def test_sigint_stops_writes_the_summary_and_exits_130(self):
        spec = self.slow_spec()
        out = os.path.join(self.d, "out")
        proc = self.start_and_wait_for_rows(spec, out, 2, "--jobs", "2")
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("interrupted", err)
        done = rows(out)
        self.assertLess(len(done), 30)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["runs"], len(done), "the summary is of what finished")
        self.assertEqual(summary["runs_total"], 30)
        # Each run ended by its own stop rule; an abandoned run leaves no row.
        self.assertTrue(all(r["stop_reason"] in ("all_arrived", "max_time") for r in done), done)
        self.assertTrue(all(r["all_arrived"] or r["sim_time"] == 60 for r in done), done)
        p = self.sweep(spec, "out", "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(rows(out)), 30)

    def test_shards_merged_equal_the_whole_sweep(self):
        spec = self.write(SPEC)
        self.assertEqual(self.sweep(spec, "all", "--jobs", "2").returncode, 0)
        for k in (1, 2, 3):
            p = self.sweep(spec, f"s{k}", "--shard", f"{k}/3", "--jobs", "1")
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertTrue(all(r["index"] % 3 == k - 1 for r in rows(os.path.join(self.d, f"s{k}"))))
        shards = [os.path.join(self.d, f"s{k}") for k in (1, 2, 3)]
        merged = os.path.join(self.d, "merged")
        p = formation("sweep", "merge", *shards, "--out", merged)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(without_wall(rows(merged)), without_wall(rows(os.path.join(self.d, "all"))))
        with open(os.path.join(merged, "summary.json")) as f:
            self.assertEqual(json.load(f)["runs"], 16)
        # A shard twice, a shard missing, another spec: refused, saying which.
        p = formation("sweep", "merge", shards[0], shards[0], shards[1], shards[2], "--out", merged + "2")
        self.assertEqual(p.returncode, 2)
        self.assertRegex(p.stderr, r"run 0 \(key [0-9a-f]{16}\) is in both")
        p = formation("sweep", "merge", shards[0], shards[2], "--out", merged + "3")
        self.assertEqual(p.returncode, 2)
        self.assertIn("5 of the sweep's 16 runs are in none of the directories (runs 1, 4, 7, 10, 13)", p.stderr)
        other = self.write(SPEC.replace("count: 2", "count: 1"), "other.yaml")
        self.assertEqual(self.sweep(other, "o1").returncode, 0)
        p = formation("sweep", "merge", shards[0], os.path.join(self.d, "o1"), "--out", merged + "4")
        self.assertEqual(p.returncode, 2)
        self.assertIn("different specs", p.stderr)

    def bad(self, text, needle, line=None):
        spec = self.write(text, "bad.yaml")
        p = self.sweep(spec, "bad")
        self.assertEqual(p.returncode, 2, p.stderr)
        m = ERROR_LINE.search(p.stderr)
        self.assertIsNotNone(m, p.stderr)
        self.assertIn(needle, p.stderr)
        if line is not None:
            self.assertEqual((m["file"], int(m["line"])), (spec, line), p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.d, "bad", "runs.jsonl")), "nothing ran")

    def test_bad_specs_are_refused_at_file_line_column(self):
        self.bad("worlds: [{scenario: thesis/ch8-concave}]\nseed: [1]\n", "unknown key 'seed'", 2)
        self.bad("worlds:\n  - scenario: no/such/world\n", "no scenario file 'no/such/world'", 2)
        self.bad("worlds: [{scenario: thesis/ch8-concave}]\nseeds: {from: 1, count: -3}\n", "seeds.count", 2)
        self.bad("worlds: [{scenario: thesis/ch8-concave}]\ngrid:\n  sim.max_time: [10, -1]\n",
                 "sim.max_time=-1", 3)
        self.bad("worlds: [{scenario: thesis/ch8-concave}]\ncontrollers:\n  - {name: x, set: {controller.typo: 1}}\n",
                 "controller.typo", 3)
        self.bad("worlds: [{scenario: thesis/ch8-concave}]\ndraws: {count: 2, keys: {sim.dt: {normal: [0, 1]}}}\n",
                 "unknown key 'normal'", 2)
        self.bad("worlds: [{scenario: thesis/ch8-concave}\n", "", None)
        self.bad("worlds: [{scenario: thesis/ch8-concave}]\nseeds: [1]\ngrid: {seed: [1, 2]}\n",
                 "list it under seeds", 3)

    def test_family_worlds_are_the_same_for_every_controller(self):
        spec = self.write("worlds:\n  - family: trap\n    params: {depth: [1.5, 3.0], mouth: 2.0}\n"
                          "seeds: [1, 2, 3]\ncontrollers:\n  - {name: vp}\n  - {name: apf, set: {controller.type: apf}}\n"
                          "set: {sim.max_time: 3}\n")
        p = self.sweep(spec, "out", "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        rs = rows(os.path.join(self.d, "out"))
        self.assertEqual(len(rs), 6)
        self.assertEqual(rs[0]["world"], "trap [depth=1.5..3, mouth=2] single")
        params = [r["world_params"] for r in rs]
        self.assertEqual(params[:3], params[3:], "the same worlds for both controllers")
        self.assertNotEqual(params[0], params[1], "another seed, another world")
        self.assertTrue(all(1.5 <= p["depth"] <= 3.0 and p["mouth"] == 2.0 for p in params), params)
        self.assertTrue(all(r["path_ratio"] is not None and r["path_ratio"] >= 0 for r in rs))
        with open(os.path.join(self.d, "out", "runs.csv")) as f:
            self.assertIn("depth=", next(csv.DictReader(f))["world_params"])
        self.bad("worlds: [{family: trap, params: {depth: [0.1, 3]}}]\n", "depth", 1)

    def test_draws_are_seeded_and_within_their_ranges(self):
        spec = self.write("worlds: [{scenario: thesis/ch8-no-obstacles}]\nset: {sim.max_time: 1}\n"
                          "draws:\n  count: 5\n  seed: 3\n  keys:\n"
                          "    controller.params.k_a: {log_uniform: [0.1, 10]}\n"
                          "    controller.params.hold_side: {choice: [true, false]}\n")
        self.assertEqual(self.sweep(spec, "a").returncode, 0)
        self.assertEqual(self.sweep(spec, "b").returncode, 0)
        a, b = rows(os.path.join(self.d, "a")), rows(os.path.join(self.d, "b"))
        self.assertEqual([r["drawn"] for r in a], [r["drawn"] for r in b])
        self.assertEqual([r["draw"] for r in a], [0, 1, 2, 3, 4])
        for r in a:
            (k, v), (k2, v2) = r["drawn"]
            self.assertEqual((k, k2), ("controller.params.k_a", "controller.params.hold_side"))
            self.assertTrue(0.1 <= float(v) <= 10)
            self.assertIn(v2, ("true", "false"))
        self.assertGreater(len({r["drawn"][0][1] for r in a}), 1)


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0], "-v"])
