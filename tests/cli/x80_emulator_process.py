"""`formation x80-emulator` as a child process for the CLI tests: started on
free ports, its robots' addresses read back, stopped by Ctrl-C with each
robot's final statistics parsed from its last lines."""
import signal
import subprocess


class EmulatorProcess:
    def __init__(self, binary, *args):
        self.proc = subprocess.Popen([binary, "x80-emulator", "--listen", "127.0.0.1:0", *args],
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

    def port(self, name):
        return int(self.addresses[name].rsplit(":", 1)[1])

    def robot_args(self):
        """--robot NAME=HOST:PORT for every robot, for `run --backend x80`."""
        return [a for name, url in self.addresses.items() for a in ("--robot", f"{name}={url}")]

    def finish(self):
        """Stops it (Ctrl-C); returns (exit status, {robot: stats}, stdout, stderr)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        out, err = self.proc.communicate(timeout=10)
        stats = {}
        for line in out.splitlines():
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
                "wheels": (float(at("wheels")), float(at("wheels", 2))),
                "x": float(at("pose")),
                "y": float(at("pose", 2)),
                "theta": float(at("pose", 3)),
            }
        return self.proc.returncode, stats, out, err
