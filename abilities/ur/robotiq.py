"""A client of the Robotiq 2F-85's ASCII socket (port 63352 of the UR controller, served by
the Robotiq URCap): `SET VAR value ...` -> `ack`, `GET VAR` -> `VAR value`.

Positions, speeds and forces are the gripper's 0..255 units (0 open, 255 closed).
"""

from __future__ import annotations

import socket
import threading
import time

ROBOTIQ_PORT = 63352
OBJ_MOVING, OBJ_OPENING_STOPPED, OBJ_CLOSING_STOPPED, OBJ_AT_POSITION = 0, 1, 2, 3
"""`GET OBJ` answers: moving, stopped on an object while opening / closing, at the requested position."""


class GripperError(RuntimeError):
    """The gripper did not do what was asked: `host` and what happened."""

    def __init__(self, host: str, message: str) -> None:
        super().__init__(f"Robotiq gripper at {host}: {message}")
        self.host = host


class RobotiqGripper:
    """One gripper at `host`:`port`; connects on first use; thread-safe."""

    def __init__(self, host: str, port: int = ROBOTIQ_PORT, timeout: float = 2.0) -> None:
        self.host, self.port, self.timeout = host, port, timeout
        self._sock: socket.socket | None = None
        self._buf = b""
        self._lock = threading.Lock()

    def _command(self, line: str) -> str:
        with self._lock:
            try:
                if self._sock is None:
                    self._sock = socket.create_connection((self.host, self.port), timeout=self.timeout)
                    self._buf = b""
                self._sock.sendall(line.encode() + b"\n")
                while b"\n" not in self._buf:
                    chunk = self._sock.recv(1024)
                    if not chunk:
                        raise OSError("connection closed")
                    self._buf += chunk
            except OSError as e:
                self.close_locked()
                raise GripperError(self.host, f"'{line}' failed: {e}") from None
            answer, self._buf = self._buf.split(b"\n", 1)
            return answer.decode(errors="replace").strip()

    def close_locked(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    def close(self) -> None:
        with self._lock:
            self.close_locked()

    def get(self, var: str) -> int:
        """The value of `var` (ACT, GTO, STA, POS, PRE, OBJ, FLT, ...)."""
        answer = self._command(f"GET {var}")
        name, _, value = answer.partition(" ")
        if name != var or not value.strip().lstrip("-").isdigit():
            raise GripperError(self.host, f"'GET {var}' answered {answer!r}")
        return int(value)

    def set(self, **values: int) -> None:
        line = "SET " + " ".join(f"{k} {v}" for k, v in values.items())
        answer = self._command(line)
        if answer != "ack":
            raise GripperError(self.host, f"'{line}' answered {answer!r}")

    def activate(self, timeout: float = 5.0) -> None:
        """Activate (STA 3) unless it is already active: reset first (`ACT 0`, `ATR 0`, wait
        for STA 0; this clears a fault), then `ACT 1` and wait for STA 3."""
        if self.get("STA") == 3 and self.get("FLT") == 0:
            return
        self.set(ACT=0, ATR=0)
        deadline = time.monotonic() + timeout
        while self.get("STA") != 0:
            if time.monotonic() > deadline:
                raise GripperError(self.host, f"did not reset after {timeout} s (STA {self.get('STA')}, FLT {self.get('FLT')})")
            time.sleep(0.02)
        self.set(ACT=1)
        while self.get("STA") != 3:
            if time.monotonic() > deadline:
                raise GripperError(self.host, f"not activated after {timeout} s (STA {self.get('STA')})")
            time.sleep(0.02)

    def move(self, position: int, speed: int, force: int, timeout: float = 5.0) -> tuple[int, int]:
        """Go to `position`; wait until it stops; return `(POS, OBJ)`."""
        self.set(POS=position, SPE=speed, FOR=force)
        self.set(GTO=1)
        deadline = time.monotonic() + timeout
        while True:
            if self.get("PRE") == position:
                obj = self.get("OBJ")
                if obj != OBJ_MOVING:
                    return self.get("POS"), obj
            if time.monotonic() > deadline:
                raise GripperError(self.host, f"still moving to {position} after {timeout} s (POS {self.get('POS')})")
            time.sleep(0.02)
