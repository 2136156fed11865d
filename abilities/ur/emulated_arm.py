"""The emulated arm behind the loopback controller: a kinematic UR5e state and a small
URScript interpreter.

Kinematic only: the joints follow the commanded motion exactly (no dynamics, no tracking
error, no collision or joint-limit checks). Joint positions [rad] are a function of wall-clock
time: `q(t)` interpolates the running motion segment; velocities [rad/s] are its derivative.
The TCP pose is the motion planner's UR5e DH forward kinematics (`dh_fk`) with a zero TCP
offset, in UR's Base frame, as `[x, y, z, rx, ry, rz]` ([m], rotation vector [rad]).

URScript: a program is a `def name():` (or `sec name():`) block, or single statements. The
interpreter runs its statements in order on its own thread (a new program aborts the running
one, as on a real controller) and understands only this subset (anything else, `speedj` and
`movel` included, stops the program with an error message in `errors`): `movej(q, a, v, t,
r)`, `servoj(q, a, v, t, lookahead_time, gain)`, `stopj(a)`, `sleep(t)`, `sync()`,
`set_tool_digital_out(n, b)`, `set_standard_digital_out(n, b)`,
`set_configurable_digital_out(n, b)`, `write_output_integer_register(n, v)`,
`write_output_float_register(n, v)`, `write_output_boolean_register(n, b)`, `textmsg(...)`.
Arguments are literals (numbers, booleans, strings, lists, `p[...]` poses).
"""

from __future__ import annotations

import ast
import math
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from abilities.motion_planner.kinematics import dh_fk

ROBOT_MODES = {3: "POWER_OFF", 4: "POWER_ON", 5: "IDLE", 7: "RUNNING"}
"""RTDE `robot_mode` values the emulator uses and their dashboard names."""
RUNTIME_STOPPED, RUNTIME_PLAYING = 1, 2
"""RTDE `runtime_state` values."""
DEFAULT_HOME: tuple[float, ...] = (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)


@dataclass
class Segment:
    """A joint motion from `q0` to `q1` [rad] between `t0` and `t0 + duration` [s] (wall
    clock); `trapezoid` gives movej's symmetric velocity profile, else linear (servoj)."""

    t0: float
    duration: float
    q0: np.ndarray
    q1: np.ndarray
    trapezoid: bool = False

    def _s(self, t: float) -> tuple[float, float]:
        """Path fraction in [0, 1] and its time derivative [1/s] at `t`."""
        if self.duration <= 0.0:
            return 1.0, 0.0
        u = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        if not self.trapezoid:
            return u, (1.0 / self.duration if 0.0 < u < 1.0 else 0.0)
        # smoothstep: zero velocity at both ends, like movej's blend-free profile
        return u * u * (3 - 2 * u), 6 * u * (1 - u) / self.duration

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        s, ds = self._s(t)
        d = self.q1 - self.q0
        return self.q0 + s * d, ds * d


class ScriptError(RuntimeError):
    """A URScript statement the emulator cannot run."""


def movej_duration(q0: np.ndarray, q1: np.ndarray, a: float, v: float) -> float:
    """Duration [s] of a synchronised joint move of the leading joint at speed `v` [rad/s]
    and acceleration `a` [rad/s^2] (trapezoid, or triangle for short moves)."""
    dist = float(np.max(np.abs(q1 - q0)))
    if dist <= 0.0:
        return 0.0
    if dist < v * v / a:
        return 2.0 * math.sqrt(dist / a)
    return dist / v + v / a


@dataclass
class EmulatedArm:
    """The state of one emulated arm; every method is thread-safe."""

    q_home: tuple[float, ...] = DEFAULT_HOME
    robot_mode: int = 7
    safety_mode: int = 1
    lock: threading.RLock = field(default_factory=threading.RLock)
    digital_out: int = 0
    """actual_digital_output_bits: 0-7 standard, 8-15 configurable, 16-17 tool."""
    int_registers: dict[int, int] = field(default_factory=dict)
    double_registers: dict[int, float] = field(default_factory=dict)
    bit_registers: dict[int, bool] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)
    messages: list[str] = field(default_factory=list)
    programs: int = 0
    """How many programs were started."""

    def __post_init__(self) -> None:
        self.t_start = time.monotonic()
        self._segment = Segment(self.t_start, 0.0, np.array(self.q_home, float), np.array(self.q_home, float))
        self._abort = threading.Event()
        self._runner: threading.Thread | None = None
        self._running = False

    # -- state ---------------------------------------------------------------------------
    def joints(self, t: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions [rad] and velocities [rad/s] now (or at monotonic time `t`)."""
        with self.lock:
            return self._segment.at(time.monotonic() if t is None else t)

    def tcp_pose(self, q: np.ndarray) -> list[float]:
        """`[x, y, z, rx, ry, rz]` of the flange in the Base frame [m, rad]."""
        m = dh_fk(q)
        return [*m[:3, 3].tolist(), *Rotation.from_matrix(m[:3, :3]).as_rotvec().tolist()]

    @property
    def runtime_state(self) -> int:
        return RUNTIME_PLAYING if self._running else RUNTIME_STOPPED

    def set_digital(self, bit: int, value: bool) -> None:
        with self.lock:
            self.digital_out = self.digital_out | (1 << bit) if value else self.digital_out & ~(1 << bit)

    def _hold(self, now: float) -> None:
        q, _ = self._segment.at(now)
        self._segment = Segment(now, 0.0, q, q)

    # -- programs ------------------------------------------------------------------------
    def run_program(self, source: str) -> None:
        """Abort the running program (the arm stops where it is) and start `source`."""
        self.stop_program()
        statements = parse_program(source)
        with self.lock:
            if self.robot_mode != 7:
                self.errors.append(f"program refused: robot mode is {ROBOT_MODES.get(self.robot_mode, self.robot_mode)}")
                return
            self._abort = threading.Event()
            self._running = True
            self.programs += 1
        self._runner = threading.Thread(target=self._run, args=(statements, self._abort), daemon=True,
                                        name="ur-emulator-program")
        self._runner.start()

    def stop_program(self) -> None:
        """Abort the running program and hold the joints where they are now."""
        self._abort.set()
        runner = self._runner
        if runner is not None and runner is not threading.current_thread():
            runner.join(timeout=2.0)
        with self.lock:
            self._hold(time.monotonic())
            self._running = False

    def _run(self, statements: list[ast.Call], abort: threading.Event) -> None:
        try:
            for call in statements:
                if abort.is_set():
                    return
                self._statement(call, abort)
        except ScriptError as e:
            with self.lock:
                self.errors.append(str(e))
        finally:
            with self.lock:
                if not abort.is_set():
                    self._running = False

    def _wait_until(self, t_end: float, abort: threading.Event) -> None:
        while not abort.is_set():
            left = t_end - time.monotonic()
            if left <= 0:
                return
            abort.wait(min(left, 0.01))

    def _motion(self, q1: Any, duration: Any, trapezoid: bool, abort: threading.Event) -> None:
        target = np.asarray(q1, dtype=float)
        if target.shape != (6,):
            raise ScriptError(f"expected 6 joint values, got {q1!r}")
        with self.lock:
            now = time.monotonic()
            # servoj segments chain from the previous target so rounding never accumulates
            start = max(now, self._segment.t0 + self._segment.duration) if not trapezoid else now
            q0 = self._segment.at(start)[0]
            dur = duration(q0, target) if callable(duration) else float(duration)
            self._segment = Segment(start, dur, q0, target, trapezoid)
        self._wait_until(start + dur, abort)

    def _statement(self, call: ast.Call, abort: threading.Event) -> None:
        name = call.func.id if isinstance(call.func, ast.Name) else "?"
        try:
            args = [ast.literal_eval(a) for a in call.args]
            kw = {k.arg: ast.literal_eval(k.value) for k in call.keywords if k.arg}
        except ValueError:
            raise ScriptError(f"{name}: only literal arguments are supported") from None

        def arg(i: int, key: str, default: Any) -> Any:
            return kw[key] if key in kw else args[i] if i < len(args) else default

        if name == "movej":
            a, v, t = float(arg(1, "a", 1.4)), float(arg(2, "v", 1.05)), float(arg(3, "t", 0.0))
            self._motion(arg(0, "q", None), (lambda q0, q1: t) if t > 0 else
                         (lambda q0, q1: movej_duration(q0, q1, a, v)), True, abort)
        elif name == "servoj":
            self._motion(arg(0, "q", None), max(float(arg(3, "t", 0.002)), 0.002), False, abort)
        elif name == "stopj":
            with self.lock:
                self._hold(time.monotonic())
        elif name == "sleep":
            self._wait_until(time.monotonic() + float(arg(0, "t", 0.0)), abort)
        elif name == "sync":
            self._wait_until(time.monotonic() + 0.002, abort)
        elif name in ("set_tool_digital_out", "set_standard_digital_out", "set_configurable_digital_out"):
            base = {"set_tool_digital_out": 16, "set_standard_digital_out": 0, "set_configurable_digital_out": 8}[name]
            n = int(arg(0, "n", 0))
            if not 0 <= n < (2 if base == 16 else 8):
                raise ScriptError(f"{name}: output {n} does not exist")
            self.set_digital(base + n, bool(arg(1, "b", False)))
        elif name == "write_output_integer_register":
            with self.lock:
                self.int_registers[int(args[0])] = int(args[1])
        elif name == "write_output_float_register":
            with self.lock:
                self.double_registers[int(args[0])] = float(args[1])
        elif name == "write_output_boolean_register":
            with self.lock:
                self.bit_registers[int(args[0])] = bool(args[1])
        elif name == "textmsg":
            with self.lock:
                self.messages.append(" ".join(str(a) for a in args))
        else:
            raise ScriptError(f"URScript function '{name}' is not supported by the emulator")


def parse_program(source: str) -> list[ast.Call]:
    """The statements of a URScript program (see the module docstring); raises
    `ScriptError` for anything that is not a call with literal arguments."""
    out: list[ast.Call] = []
    for lineno, raw in enumerate(source.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line or line == "end" or line.startswith(("def ", "sec ")):
            continue
        try:
            node = ast.parse(line.replace("p[", "["), mode="eval").body
        except SyntaxError:
            raise ScriptError(f"line {lineno}: cannot parse {line!r}") from None
        if not isinstance(node, ast.Call) or not isinstance(node.func, ast.Name):
            raise ScriptError(f"line {lineno}: only function calls are supported, got {line!r}")
        out.append(node)
    return out
