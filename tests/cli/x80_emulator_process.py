"""`formation x80-emulator` as a child process for the CLI tests: started on
free ports, its robots' addresses read back, its reports of each robot's
state read as they come (with report_every), stopped by Ctrl-C with each
robot's final statistics parsed from its last lines."""
import signal
import subprocess
import threading
import time


def parse_stats(lines):
    """{robot: stats} from the emulator's report lines; later lines win."""
    stats = {}
    for line in lines:
        if " frames " not in line:
            continue
        words = line.split()
        at = lambda key, k=1: words[words.index(key) + k]
        stats[words[1]] = {
            "frames": int(at("frames")),
            "ignored": int(at("ignored")),
            "watchdog": int(at("stops")),
            "dropped": int(at("bytes")),
            "bad_crc": int(at("crc")),
            "foreign": int(at("foreign")) if "foreign" in words else None,
            "wheels": (float(at("wheels")), float(at("wheels", 2))),
            "x": float(at("pose")),
            "y": float(at("pose", 2)),
            "theta": float(at("pose", 3)),
        }
    return stats


class EmulatorProcess:
    def __init__(self, binary, *args, report_every=None):
        extra = ["--report-every", str(report_every)] if report_every else []
        self.proc = subprocess.Popen([binary, "x80-emulator", "--listen", "127.0.0.1:0", *extra, *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.addresses = {}  # robot name -> "HOST:PORT"
        while True:
            line = self.proc.stdout.readline()
            if not line:
                raise AssertionError("the emulator ended: " + self.proc.stderr.read())
            if "serving" in line:
                break
            name, url = line.split(": ", 1)[1].strip().split(" on udp://")
            self.addresses[name] = url
        self._lines = []
        self._lock = threading.Lock()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stdout:
            with self._lock:
                self._lines.append(line)

    def port(self, name):
        return int(self.addresses[name].rsplit(":", 1)[1])

    def robot_args(self):
        """--robot NAME=HOST:PORT for every robot, for `run --backend x80`."""
        return [a for name, url in self.addresses.items() for a in ("--robot", f"{name}={url}")]

    def latest(self, name):
        """The robot's state in the emulator's latest report (needs report_every)."""
        with self._lock:
            return parse_stats(self._lines).get(name)

    def wait_report(self):
        """Waits for a report made after now; returns {robot: stats} as of it."""
        with self._lock:
            seen = len(self._lines)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            with self._lock:
                fresh = self._lines[seen:]
            stats = parse_stats(fresh)
            if len(stats) == len(self.addresses):
                return stats
            time.sleep(0.02)
        raise AssertionError("the emulator made no report")

    def finish(self):
        """Stops it (Ctrl-C); returns (exit status, {robot: stats}, stdout, stderr)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        self.proc.wait(timeout=10)
        self._reader.join(timeout=10)
        err = self.proc.stderr.read()
        with self._lock:
            out = "".join(self._lines)
        return self.proc.returncode, parse_stats(self._lines), out, err
