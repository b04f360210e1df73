"""A UDP proxy between `formation run --backend x80` (the host) and one
robot of `formation x80-emulator`, for the CLI tests: it forwards both ways
and, from `after` seconds on, misbehaves as `mode` says.

- "replay": the host is sent the robot's recorded datagrams again, from the
  first, at the pace they came, over and over; the robot's fresh ones are
  dropped. A replaying attacker, or a confused bridge.
- "drop_commands": what the host sends is dropped; feedback still comes. A
  link that fails one way: the robot does not hear the stop.

It notes when, after misbehaving began, the host first sent a suspend
(message 30, the end of every stop)."""
import select
import socket
import threading
import time

SUSPEND = 30


def message_ids(datagram):
    """The data ids of the X80 frames in a datagram (0x5E 0x02 dev 0 id len ...)."""
    ids = []
    i = 0
    while i + 6 <= len(datagram):
        if datagram[i] == 0x5E and datagram[i + 1] == 0x02:
            ids.append(datagram[i + 4])
            i += 6 + datagram[i + 5] + 3
        else:
            i += 1
    return ids


class UdpProxy:
    def __init__(self, robot_port, mode, after):
        assert mode in ("replay", "drop_commands")
        self.mode, self.after = mode, after
        self.front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.front.bind(("127.0.0.1", 0))
        self.back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.back.connect(("127.0.0.1", robot_port))
        self.stop_after_misbehaving = None  # seconds from the start of misbehaving to the host's first suspend
        self.replayed = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    @property
    def address(self):
        return f"127.0.0.1:{self.front.getsockname()[1]}"

    def close(self):
        self._stop.set()
        self._thread.join(timeout=5)
        self.front.close()
        self.back.close()

    def _run(self):
        start = time.monotonic()
        host = None
        recorded = []  # (t, datagram) from the robot
        replay_from = None  # (when the loop began, index)
        index = 0
        while not self._stop.is_set():
            ready, _, _ = select.select([self.front, self.back], [], [], 0.002)
            now = time.monotonic() - start
            misbehaving = now >= self.after
            if self.front in ready:
                data, host = self.front.recvfrom(4096)
                if misbehaving and self.stop_after_misbehaving is None and SUSPEND in message_ids(data):
                    self.stop_after_misbehaving = now - self.after
                if not (misbehaving and self.mode == "drop_commands"):
                    try:
                        self.back.send(data)
                    except ConnectionRefusedError:
                        pass
            if self.back in ready:
                try:
                    data = self.back.recv(4096)
                except ConnectionRefusedError:
                    data = None
                if data is not None and not (misbehaving and self.mode == "replay"):
                    recorded.append((now, data))
                    if host:
                        self.front.sendto(data, host)
            if misbehaving and self.mode == "replay" and recorded and host:
                if replay_from is None or index == len(recorded):
                    replay_from, index = now, 0
                while index < len(recorded) and recorded[index][0] - recorded[0][0] <= now - replay_from:
                    self.front.sendto(recorded[index][1], host)
                    self.replayed += 1
                    index += 1
