#!/usr/bin/env python3
"""A run's files are never lost or mixed (docs/outputs.md, "Safe outputs"):
a full disk or any write error is exit 2 and no complete metrics.json; a
signal ends a simulated run with complete outputs and exit 130; a killed
run leaves only whole rows and nothing that looks complete; a run into a
used directory leaves none of the earlier run's files; `render` refuses
files of different runs and runs that did not finish.

No timing is asserted: waits are for something to happen, with generous
timeouts only against hangs.

usage: test_outputs_safety.py FORMATION_CLI SOURCE_DIR
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

CLI = SRC = CHECK = None
HANG = 300  # seconds: only a hang takes this long

# A run that goes on until it is stopped: the robot arrives in about 31 s,
# then waits for max_time (10^6 steps).
ENDLESS = ["thesis/ch8-one-obstacle", "--set", "sim.stop=max_time", "--set", "sim.max_time=100000"]


def formation(*args, cwd=None):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=HANG, cwd=cwd)


def metrics(out):
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def first_line(path):
    with open(path) as f:
        return f.readline().rstrip("\n")


def check_run(out):
    p = subprocess.run([sys.executable, CHECK, out], capture_output=True, text=True, timeout=HANG)
    return p.returncode, p.stdout + p.stderr


def start_endless(out, *extra):
    """An endless run, returned once rows have reached its trajectory."""
    proc = subprocess.Popen([CLI, "run", *ENDLESS, "--out", out, "--quiet", *extra], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    partial = os.path.join(out, "trajectory.csv.partial")
    deadline = time.monotonic() + HANG
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            with open(partial) as f:
                if sum(1 for _ in f) > 10:
                    return proc
        except FileNotFoundError:
            pass
        time.sleep(0.1)
    proc.kill()
    out_text, err_text = proc.communicate()
    raise AssertionError(f"no rows reached {partial}: exit {proc.returncode}, {err_text}")


def tiny_tmpfs_works():
    if not shutil.which("unshare"):
        return False
    p = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", "sh", "-c",
                        "mount -t tmpfs -o size=8k none /tmp"], capture_output=True, timeout=60)
    return p.returncode == 0


class FullDiskAndWriteErrors(unittest.TestCase):
    def run_on_tmpfs(self, size, *extra):
        """formation run into a fresh tmpfs of `size` bytes, mounted in a
        private namespace (no root needed); returns (exit, stderr, listing
        of the run directory, metrics.json's text or None)."""
        script = ('mount -t tmpfs -o size="$1" none "$2" && "$3" run thesis/ch8-one-obstacle --out "$2/run" --quiet '
                  '"${@:4}"; rc=$?; ls -A "$2/run"; echo; cat "$2/run/metrics.json" 2>/dev/null; exit $rc')
        with tempfile.TemporaryDirectory() as mnt:
            p = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", "bash", "-c", script, "sh",
                                str(size), mnt, CLI, *extra], capture_output=True, text=True, timeout=HANG)
        listing, _, metrics_text = p.stdout.partition("\n\n")
        return p.returncode, p.stderr, listing.split(), metrics_text.strip() or None

    def test_a_full_disk_is_exit_2_and_leaves_no_metrics(self):
        if not tiny_tmpfs_works():
            self.skipTest("no tmpfs can be mounted in a user namespace here")
        # 8 KiB: the scenario fits, the trajectory does not. 48 KiB: the
        # trajectory (about 31 KB) fits, the snapshots do not.
        for size, extra in ((8192, []), (49152, ["--snapshots", "10"])):
            with self.subTest(size=size):
                rc, err, listing, text = self.run_on_tmpfs(size, *extra)
                self.assertEqual(rc, 2, err)
                self.assertIn("No space left on device", err)
                self.assertRegex(err, r"formation: error: cannot write '[^']*/run/[^']+'")
                self.assertIsNone(text, "no metrics.json")
                self.assertNotIn("metrics.json", listing)
                self.assertEqual([n for n in listing if n.startswith(".tmp-")], [], "no temporary left")
        rc, err, listing, text = self.run_on_tmpfs(1 << 20)
        self.assertEqual(rc, 0, err)
        self.assertTrue(json.loads(text)["complete"])

    def test_a_failed_last_write_is_exit_2_and_no_metrics(self):
        # metrics.json, written last, cannot replace a directory.
        with tempfile.TemporaryDirectory() as d:
            os.mkdir(os.path.join(d, "metrics.json"))
            p = formation("run", "thesis/ch8-one-obstacle", "--out", d, "--quiet")
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(f"cannot write '{d}/metrics.json'", p.stderr)
            self.assertTrue(os.path.isdir(os.path.join(d, "metrics.json")), "not ours: left alone")
            self.assertTrue(os.path.exists(os.path.join(d, "final.png")), "written before it")
            self.assertEqual([n for n in os.listdir(d) if n.startswith(".tmp-")], [])


class Signals(unittest.TestCase):
    def interrupt(self, sig, *extra):
        with tempfile.TemporaryDirectory() as out:
            proc = start_endless(out, *extra)
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=HANG)
            self.assertEqual(proc.returncode, 130, err)
            self.assertIn("interrupted at", err)
            m = metrics(out)
            self.assertEqual(m["stop_reason"], "interrupted")
            self.assertTrue(m["complete"])
            self.assertEqual(first_line(os.path.join(out, "trajectory.csv")), "t,robot,x,y,theta,v,omega")
            self.assertEqual(m["trajectory_bytes"], os.path.getsize(os.path.join(out, "trajectory.csv")))
            self.assertFalse(os.path.exists(os.path.join(out, "trajectory.csv.partial")))
            self.assertTrue(os.path.exists(os.path.join(out, "final.png")))
            rc, text = check_run(out)
            self.assertEqual(rc, 0, text)
            p = formation("render", out, "--out", os.path.join(out, "again"), "--quiet")
            self.assertEqual(p.returncode, 0, p.stderr)

    def test_sigint_ends_a_simulated_run_with_complete_outputs(self):
        self.interrupt(signal.SIGINT)

    def test_sigterm_on_several_threads(self):
        # TBB's workers are started after the signals are blocked, so none of them takes it.
        self.interrupt(signal.SIGTERM, "--threads", "3")

    def test_sighup_ends_a_simulated_run_with_complete_outputs(self):
        self.interrupt(signal.SIGHUP, "--threads", "2")

    def test_sigquit_ends_a_simulated_run_with_complete_outputs(self):
        self.interrupt(signal.SIGQUIT)

    def test_a_killed_run_leaves_whole_rows_and_nothing_complete(self):
        with tempfile.TemporaryDirectory() as out:
            proc = start_endless(out)
            proc.kill()
            proc.communicate(timeout=HANG)
            self.assertEqual(proc.returncode, -signal.SIGKILL)
            self.assertFalse(os.path.exists(os.path.join(out, "metrics.json")))
            self.assertFalse(os.path.exists(os.path.join(out, "trajectory.csv")))
            with open(os.path.join(out, "trajectory.csv.partial"), "rb") as f:
                data = f.read()
            self.assertTrue(data.endswith(b"\n"), "ends at a row's end")
            lines = data.decode().splitlines()
            self.assertEqual(lines[0], "t,robot,x,y,theta,v,omega")
            for line in lines[1:]:
                fields = line.split(",")
                self.assertEqual(len(fields), 7, line)
                [float(v) for v in fields]
            p = formation("render", out)
            self.assertEqual(p.returncode, 2)
            self.assertIn("does not hold a complete run", p.stderr)
            self.assertIn("metrics.json", p.stderr)


class UsedDirectories(unittest.TestCase):
    def test_a_second_run_leaves_none_of_the_first_runs_files(self):
        with tempfile.TemporaryDirectory() as out:
            p = formation("run", "thesis/ch9-platoon", "--out", out, "--quiet", "--snapshots", "20", "--gif",
                          "--plots", "--replay")
            self.assertEqual(p.returncode, 0, p.stderr)
            first = metrics(out)["run_id"]
            before = set(os.listdir(out))
            for name in ("snap-0000.0s.png", "run.gif", "replay.html", "trajectory.csv", "plots"):
                self.assertIn(name, before)
            self.assertIn("min_separation.svg", os.listdir(os.path.join(out, "plots")))
            # What a user put there, and what a killed run left.
            for name in ("notes.txt", "snap-notes.txt", "final.png.bak", "trajectory.csv.partial",
                         ".tmp-abc123-final.png", os.path.join("plots", "mine.svg")):
                with open(os.path.join(out, name), "w") as f:
                    f.write("x")
            os.mkdir(os.path.join(out, "run.mp4"))  # a directory of that name is not ours

            p = formation("run", "thesis/ch8-one-obstacle", "--out", out, "--quiet", "--no-trajectory")
            self.assertEqual(p.returncode, 0, p.stderr)
            m = metrics(out)
            self.assertNotEqual(m["run_id"], first)
            self.assertEqual(first_line(os.path.join(out, "scenario.yaml")), f"# run_id: {m['run_id']}")
            self.assertEqual(sorted(os.listdir(out)), ["final.png", "final.png.bak", "metrics.json", "notes.txt",
                                                       "plots", "run.mp4", "scenario.yaml", "snap-notes.txt"])
            self.assertEqual(os.listdir(os.path.join(out, "plots")), ["mine.svg"])

    def test_plots_left_empty_are_removed(self):
        with tempfile.TemporaryDirectory() as out:
            self.assertEqual(formation("run", "thesis/ch8-one-obstacle", "--out", out, "--quiet", "--plots")
                             .returncode, 0)
            self.assertEqual(formation("run", "thesis/ch8-one-obstacle", "--out", out, "--quiet").returncode, 0)
            self.assertEqual(sorted(os.listdir(out)), ["final.png", "metrics.json", "scenario.yaml",
                                                       "trajectory.csv"])


class RenderRefuses(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.runs = []
        for name, seed in (("a", "1"), ("b", "2")):  # two runs that differ
            out = os.path.join(cls.tmp, name)
            p = formation("run", "thesis/ch8-one-obstacle", "--out", out, "--quiet", "--set", "sim.max_time=" + seed)
            assert p.returncode == 0, p.stderr
            cls.runs.append(out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def copy(self):
        d = tempfile.mkdtemp(dir=self.tmp)
        shutil.rmtree(d)
        shutil.copytree(self.runs[0], d)
        return d

    def refused(self, d, *words):
        p = formation("render", d, "--out", os.path.join(self.tmp, "drawn"))
        self.assertEqual(p.returncode, 2, p.stderr)
        for w in words:
            self.assertIn(w, p.stderr)
        self.assertNotIn("internal error", p.stderr)

    def test_a_run_directory_of_one_complete_run_renders(self):
        p = formation("render", self.copy(), "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_files_of_two_runs(self):
        a, b = metrics(self.runs[0])["run_id"], metrics(self.runs[1])["run_id"]
        d = self.copy()
        shutil.copy(os.path.join(self.runs[1], "trajectory.csv"), d)
        self.refused(d, "mixes runs", f"{d}/trajectory.csv is not the trajectory {d}/metrics.json of run {a}")
        d = self.copy()
        shutil.copy(os.path.join(self.runs[1], "scenario.yaml"), d)
        self.refused(d, "mixes runs", f"{d}/scenario.yaml of run {b}")

    def test_a_run_that_did_not_finish(self):
        d = self.copy()
        os.remove(os.path.join(d, "metrics.json"))
        self.refused(d, "does not hold a complete run", f"there is no {d}/metrics.json")
        d = self.copy()
        with open(os.path.join(d, "metrics.json")) as f:
            m = json.load(f)
        m["complete"] = False
        with open(os.path.join(d, "metrics.json"), "w") as f:
            json.dump(m, f)
        self.refused(d, "does not hold a complete run", 'does not say "complete": true')


if __name__ == "__main__":
    CLI, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    CHECK = os.path.join(SRC, "tools", "check_run.py")
    unittest.main(argv=[sys.argv[0], "-v"])
